# scaling.gp -- ns per incoherent ray against triangle count, log-log,
# for each of durer's structures and Embree (gnuplot -e "data=...; out=...").
set terminal svg size 720,480 dynamic font "sans,12"
set output out
set logscale xy
set format x "10^{%L}"
set xlabel "triangles in the mesh (N)"
set ylabel "ns per ray (one thread, incoherent)"
set key top left
set grid
# The first line of the data names the columns: triangles, then durer's
# structures in durer_accel order, then embree.
set key autotitle columnhead
plot for [c=2:*] data using 1:c with linespoints
