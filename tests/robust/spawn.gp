# spawn.gp -- the spawn families' stability chart (F13-F15, issue 14): per
# family and variant, the rate of each failure the lab asserts away, summed
# over the structures and both queries (the default methods only: the
# families run no other).  Zero sits in its own band (zero_band.gp).
#   call "spawn.gp" csv output
# Columns are spawn.csv's (f_spawn.c's spawn_header).
file = ARG1
if (system("test -s " . file . " && echo 1") ne "1") {
    print "spawn.gp: no ", file, ": ", ARG2, " not drawn"
} else {
    # one line per family and variant, in the CSV's order: index, label,
    # then the rates of re-hits, leaks, wrong sides (per spawned ray), lost
    # shadow hits (per blocked segment) and false shadows (per clear one)
    rates = "awk -F, 'NR > 1 { k = $1 \" \" $2; if (!(k in at)) { at[k] = n; name[n++] = k }" . \
            " i = at[k]; s[i] += $9; w[i] += $13; r[i] += $14; l[i] += $15; st[i] += $17; ls[i] += $18; ct[i] += $19; fs[i] += $20 }" . \
            " function q(a, b) { return b > 0 ? a / b : 0 }" . \
            " END { for (i = 0; i < n; i++) printf \"%d,%s,%.17g,%.17g,%.17g,%.17g,%.17g\\n\", i, name[i]," . \
            " q(r[i], s[i]), q(l[i], s[i]), q(w[i], s[i]), q(ls[i], st[i]), q(fs[i], ct[i]) }' " . file
    count = int(system(rates . " | wc -l"))
    top = real(system(rates . " | awk -F, '{ for (c = 3; c <= 7; c++) if ($c > m) m = $c } END { print m + 0 }'"))
    low = real(system(rates . " | awk -F, '{ for (c = 3; c <= 7; c++) if ($c > 0 && (m == 0 || $c < m)) m = $c } END { print m + 0 }'"))
    set output ARG2
    set title "F13-F15 spawned rays: failures per family (every structure, cast and occluded)"
    unset logscale x
    set xrange [-0.6 : count - 0.4]
    set xtics rotate by -30 nomirror
    set xtics ()
    do for [i = 0 : count - 1] {
        set xtics add (system(rates . sprintf(" | awk -F, '$1 == %d { print $2 }'", i)) i)
    }
    unset xlabel
    set ylabel "failure rate"
    call (system("dirname " . ARG0) . "/zero_band.gp") (sprintf("%.17g", low)) (sprintf("%.17g", top))
    lift(y) = y > 0 ? y : zero_band_y
    set key outside right top vertical
    # each kind a little apart along x, so that zeros do not cover each other
    plot "< " . rates using ($1 - 0.24):(lift($3)) with points pt 7 ps 0.8 lc rgb "#c0392b" title "re-hits", \
         "< " . rates using ($1 - 0.12):(lift($4)) with points pt 5 ps 0.75 lc rgb "#2471a3" title "leaks", \
         "< " . rates using ($1):(lift($5)) with points pt 9 ps 0.9 lc rgb "#7d3c98" title "wrong-side origins", \
         "< " . rates using ($1 + 0.12):(lift($6)) with points pt 11 ps 0.9 lc rgb "#1e8449" title "lost shadow hits", \
         "< " . rates using ($1 + 0.24):(lift($7)) with points pt 13 ps 0.8 lc rgb "#b9770e" title "false shadows"
    unset object 1
    unset arrow 1
    set ytics autofreq
    set xtics autofreq norotate
    set title ""
}
