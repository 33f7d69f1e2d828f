# charts.gp -- the accuracy lab's charts from its CSV (make robust):
#   gnuplot -e "dir='build/robust'" tests/robust/charts.gp
# Speed against accuracy (one point per method and precision, the default
# ringed), and stability curves (error against the swept parameter, one line
# per method).  Column numbers are those of tests/robust/csv.c.
if (!exists("dir")) dir = "build/robust"
here = system("dirname " . ARG0)
curve = here . "/curve.gp"
set terminal svg size 760,480 dynamic noenhanced font "sans,11"
set datafile separator ","
set grid
set key outside right top
set offsets graph 0.08, graph 0.08, graph 0.15, graph 0.05
set logscale y
set format y "%.0e"

# ------------------------------------------------ speed against accuracy
speed = dir . "/speed_accuracy.csv"
speedchart = here . "/speed.gp"
set terminal svg size 1200,800 dynamic noenhanced font "sans,12"
call (speedchart) (speed) 9 (dir."/speed_accuracy_wrong.svg") "Speed against misclassification" "misclassified rays (rate)"
call (speedchart) (speed) 19 (dir."/speed_accuracy_ulps.svg") "Speed against t error" "t error p99 (ulps)"
set terminal svg size 760,480 dynamic noenhanced font "sans,11"
set ytics autofreq
set key outside right top vertical Right noreverse spacing 1 samplen 4 font ",11"
set key outside right top
set autoscale y

# ------------------------------------------------------ stability curves
set logscale x
set format x "%.0e"
f1 = dir . "/f1_shared_edge.csv"
call (curve) (f1) "scale=1" 16 1.0e-5 (dir."/f1_cracks_scale1.svg") "F1 shared edge, scale 1: cracks" "translation" "rays through neither triangle" 0.1
call (curve) (f1) "scale=0.01" 16 1.0e-5 (dir."/f1_cracks_scale001.svg") "F1 shared edge, scale 1e-2: cracks" "translation" "rays through neither triangle" 0.1

f4 = dir . "/f4_hard_triangles.csv"
call (curve) (f4) "aspect" 9 1.0e-5 (dir."/f4_slivers.svg") "F4 slivers: misclassification" "aspect ratio" "misclassified rays" 0
call (curve) (f4) "aspect" 19 0.5 (dir."/f4_slivers_ulps.svg") "F4 slivers: t error" "aspect ratio" "t error p99 (ulps)" 0
call (curve) (f4) "size" 9 1.0e-5 (dir."/f4_size.svg") "F4 tiny and huge triangles (1 from the origin): misclassification" "size" "misclassified rays" 0
call (curve) (f4) "grazing" 19 0.5 (dir."/f4_grazing_ulps.svg") "F4 grazing rays: t error" "angle to the plane (rad)" "t error p99 (ulps)" 0
call (curve) (f4) "grazing" 9 1.0e-5 (dir."/f4_grazing.svg") "F4 grazing rays: misclassification" "angle to the plane (rad)" "misclassified rays" 0

f5 = dir . "/f5_spheres.csv"
call (curve) (f5) "far silhouette" 9 1.0e-5 (dir."/f5_far_silhouette.svg") "F5 small sphere far away: silhouette band" "distance / radius" "misclassified rays" 0
call (curve) (f5) "far core" 19 0.5 (dir."/f5_far_core_ulps.svg") "F5 small sphere far away: t error in the core" "distance / radius" "t error p99 (ulps)" 0
call (curve) (f5) "huge close core" 19 0.5 (dir."/f5_huge_close_ulps.svg") "F5 huge sphere, eye 1 above it: t error" "radius" "t error p99 (ulps)" 0
call (curve) (f5) "huge close silhouette" 9 1.0e-5 (dir."/f5_huge_close_silhouette.svg") "F5 huge sphere, eye 1 above it: horizon band" "radius" "misclassified rays" 0
call (curve) (f5) "translated silhouette" 9 1.0e-5 (dir."/f5_translated_silhouette.svg") "F5 sphere and eye far from the origin: silhouette band" "translation" "misclassified rays" 0

f6 = dir . "/f6_self_intersection.csv"
call (curve) (f6) "self-hits" 9 1.0e-5 (dir."/f6_self_hits.svg") "F6 shadow rays hitting their own surface" "gap to the occluder" "self-hit rate" 0
call (curve) (f6) "light leaks" 9 1.0e-5 (dir."/f6_light_leaks.svg") "F6 shadow rays missing the occluder" "gap to the occluder" "light-leak rate" 0

f8 = dir . "/f8_far_from_origin.csv"
do for [prim in "sphere triangle box"] {
    call (curve) (f8) (prim) 9 1.0e-5 (dir."/f8_far_".prim.".svg") ("F8 ".prim." translated far from the origin: misclassification") "translation" "misclassified rays" 0
    call (curve) (f8) (prim) 21 1.0e-17 (dir."/f8_far_".prim."_rel.svg") ("F8 ".prim." translated far from the origin: t error") "translation" "max relative t error" 0
}

f9 = dir . "/f9_transforms.csv"
do for [prim in "sphere triangle"] {
    call (curve) (f9) (prim) 19 0.5 (dir."/f9_".prim."_ulps.svg") ("F9 instanced ".prim.": t error") "cond(M)" "t error p99 (ulps)" 0
    call (curve) (f9) (prim) 23 1.0e-18 (dir."/f9_".prim."_normal.svg") ("F9 instanced ".prim.": normal error") "cond(M)" "max normal angle error (rad)" 0
}

f10 = dir . "/f10_csg.csv"
if (system("test -s " . f10 . " && echo 1") eq "1") {
    do for [op in "union intersection difference"] {
        call (curve) (f10) (op) 9 1.0e-5 (dir."/f10_".op.".svg") ("F10 CSG ".op.": wrong surface") "gap between faces" "wrong-surface rate" 0
    }
}

unset logscale x
set format x "%g"
call (here . "/spawn.gp") (dir . "/spawn.csv") (dir . "/spawn_stability.svg")
set xrange [*:*]
f2 = dir . "/f2_vertex_fans.csv"
call (curve) (f2) "translation=0" 16 1.0e-5 (dir."/f2_cracks.svg") "F2 vertex fans at the origin: cracks" "triangles around the vertex" "rays through no triangle" 0
call (curve) (f2) "translation=1e+06" 16 1.0e-5 (dir."/f2_cracks_far.svg") "F2 vertex fans 1e6 from the origin: cracks" "triangles around the vertex" "rays through no triangle" 0

