# speed.gp -- one speed-against-accuracy chart: a panel per primitive, a
# marker per method and precision (named in the panel's key, so no label
# can sit on another), the default ringed, the Pareto front dashed, and
# zero drawn as its own band below the log axis, never as a value.
#   call "speed.gp" csv ycolumn output title ylabel
# Columns are those of tests/robust/csv.c: 1 primitive, 2 method,
# 3 precision, 4 default, 24 ns per ray (the fastest pass), 25 the slowest
# round's fastest pass (the error bar's right end).
file = ARG1
ycol = int(ARG2)
set output ARG3
set multiplot layout 2,2 title ARG4 . "\n(bars: the fastest and the slowest of 5 timing rounds; dashed: the Pareto front)"
set xlabel "ns per ray (durer_cast, same run)"
set ylabel ARG5
set key outside right top vertical Left reverse spacing 1.5 samplen 1.5 font ",10"
set xtics autofreq font ",9"
zero_band = system("dirname " . ARG0) . "/zero_band.gp"
unset logscale x
set grid xtics ytics
do for [prim in "sphere triangle box transform"] {
    awk = sprintf("awk -F, -v p=%s -v c=%d 'NR>1 && $1==p", prim, ycol)
    methods = system(awk . " {print $2\"/\"$3}' " . file)
    # A shape and colour per method, filled for double and open for float.
    method_no = system(awk . " {if (!($2 in n)) n[$2] = ++k; print n[$2]}' " . file)
    is_float = system(awk . " {print ($3 == \"float\")}' " . file)
    top = real(system(awk . " {if ($c > m) m = $c} END {print m + 0}' " . file))
    low = real(system(awk . " && $c > 0 {if (m == 0 || $c < m) m = $c} END {print m + 0}' " . file))
    fast = real(system(awk . " {if (m == 0 || $24 < m) m = $24} END {print m + 0}' " . file))
    slow = real(system(awk . " {if ($25 > m) m = $25} END {print m + 0}' " . file))
    set xrange [fast - 0.1 * (slow - fast) - 1 : slow + 0.1 * (slow - fast) + 1]
    call (zero_band) (sprintf("%.17g", low)) (sprintf("%.17g", top))
    set title prim
    # The front as a staircase: from above the fastest method, down through
    # every method that beats all faster ones, and on to the right edge, so
    # that everything above and to the right of it is dominated.
    front = system(sprintf("awk -F, -v p=%s -v c=%d 'NR>1 && $1==p {print $24, ($c > 0 ? $c : -1)}' %s " \
        . "| sort -g | awk 'NR==1 {print $1 \",1e300\"} NR==1 || $2 < best {best = $2; print $1 \",\" $2} " \
        . "END {print \"1e300,\" best}'", prim, ycol, file))
    set print ARG3 . ".front"
    print front
    unset print
    zero(y) = y > 0 ? y : zero_band_y
    plot for [k = 1 : words(methods)] file skip 1 \
            using ((strcol(1) eq prim) && (strcol(2) . "/" . strcol(3) eq word(methods, k)) ? $24 : NaN) \
                  :(zero(column(ycol))):24:25 \
            with xerrorbars pt (int(word("5 9 11 13 15", int(word(method_no, k)))) - int(word(is_float, k))) \
                 ps 0.9 lw 1.5 lc int(word(method_no, k)) \
            title word(methods, k) . (system(awk . " && $2\"/\"$3==\"" . word(methods, k) . "\" {print $4}' " . file) \
                  eq "1" ? " (default)" : ""), \
         file skip 1 using ((strcol(1) eq prim) && $4 == 1 ? $24 : NaN):(zero(column(ycol))) \
            with points pt 6 ps 2.2 lw 2.5 lc rgb "black" title "the default", \
         ARG3 . ".front" using 1:(zero($2)) with steps dashtype 2 lw 1.5 lc rgb "#333333" notitle
    unset object 1
    unset arrow 1
}
unset multiplot
set ytics autofreq
set xtics autofreq font ""
set autoscale xy
system("rm -f " . ARG3 . ".front")
