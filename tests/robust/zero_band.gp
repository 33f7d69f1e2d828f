# zero_band.gp -- a log y axis with zero drawn as its own band below it:
#   call "zero_band.gp" LOW TOP
# LOW is the smallest value above zero (0 if there is none), TOP the
# largest.  The axis starts a half decade below LOW; the band, labelled
# "0", sits a decade below that, across a dotted break.  Afterwards
# zero_band_y is where a zero is drawn (plot zero values at it).
zero_band_low = real(ARG1)
zero_band_top = real(ARG2)
zero_band_some = zero_band_low > 0
if (!zero_band_some) { zero_band_low = 1; zero_band_top = 1 }
zero_band_axis = 10 ** (floor(log10(zero_band_low) - 0.5))
zero_band_y = zero_band_axis / 30.0
set logscale y
set yrange [zero_band_y / 3.0 : (zero_band_some ? zero_band_top * 4 : zero_band_y * 30)]
set ytics ("0" zero_band_y)
zero_band_first = int(log10(zero_band_axis))
zero_band_last = int(ceil(log10(zero_band_top * 4)))
zero_band_step = zero_band_last - zero_band_first > 7 ? 2 : 1
if (zero_band_some) {
    do for [e = zero_band_first : zero_band_last : zero_band_step] { set ytics add (sprintf("1e%d", e) 10.0 ** e) }
}
set object 1 rectangle from graph 0, first zero_band_y / 2.4 to graph 1, first zero_band_y * 2.4 \
    fillcolor rgb "#e8e8e8" fillstyle solid noborder behind
unset arrow 1
if (zero_band_some) {
    set arrow 1 from graph 0, first zero_band_axis / 1.8 to graph 1, first zero_band_axis / 1.8 \
        nohead dashtype 3 lc rgb "#999999"
}
