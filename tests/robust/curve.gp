# curve.gp -- one stability chart: a column of one variant of a lab CSV
# against the swept parameter, one line per method (the default drawn bold).
#   call "curve.gp" csv variant ycolumn floor output title xlabel ylabel xfloor
# Columns are those of tests/robust/csv.c (x is 6); method names must not
# hold spaces (the list of lines is split on them).  Zeros cannot sit on a
# log axis: y values below `floor` count as zero and are drawn in a band of
# their own below the axis (zero_band.gp); x values below `xfloor` (if not
# 0) are drawn at it, as the x label says.
file = ARG1
variant = ARG2
methods = system(sprintf("awk -F, -v v=\"%s\" 'NR>1 && $1==v && !seen[$2\"/\"$3]++ {print $2\"/\"$3}' %s 2>/dev/null", variant, file))
if (strlen(methods) == 0) {
    print "curve.gp: no rows for ", variant, " in ", file, ": ", ARG5, " not drawn"
} else {
    ycol = int(ARG3)
    yfloor = real(ARG4)  # gnuplot reads "1.0e-5", not "1e-5"
    set output ARG5
    set title ARG6
    xfloor = real(ARG9)
    set xlabel ARG7 . (xfloor > 0 ? sprintf("  (0 drawn at %g)", xfloor) : "")
    set ylabel ARG8
    awk = sprintf("awk -F, -v v=\"%s\" -v c=%d -v f=%.17g 'NR>1 && $1==v", variant, ycol, yfloor)
    top = real(system(awk . " {if ($c > m) m = $c} END {print m + 0}' " . file))
    low = real(system(awk . " && $c >= f {if (m == 0 || $c < m) m = $c} END {print m + 0}' " . file))
    call (system("dirname " . ARG0) . "/zero_band.gp") (sprintf("%.17g", low)) (sprintf("%.17g", top))
    default = system(sprintf("awk -F, -v v=\"%s\" 'NR>1 && $1==v && $4==1 {print $2\"/\"$3; exit}' %s", variant, file))
    lift(y) = y < yfloor ? zero_band_y : y
    liftx(x) = x < xfloor ? xfloor : x
    label(a, b) = a . "/" . b
    plot for [m in methods] file skip 1 \
         using ((strcol(1) eq variant) && (label(strcol(2), strcol(3)) eq m) ? liftx($6) : NaN):(lift(column(ycol))) \
         with linespoints lw (m eq default ? 3 : 1.2) pt 7 ps 0.6 title (m eq default ? m." (default)" : m)
    unset object 1
    unset arrow 1
    set ytics autofreq
}
