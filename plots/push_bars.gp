# The push study's answer: foothold prediction error (apex prediction, 4.3) per leg and over
# all legs, RMS and max, one bar per configuration.
# Variables: csv (push_summary.csv: robot, configuration, status, leg, touchdowns,
# rms_pred_error, max_pred_error, ...), configs (names), title, out (PNG).
set datafile separator ','
set terminal pngcairo size 1000,800 font 'Sans,11' noenhanced
set output out
set multiplot layout 2, 1 title title
set grid ytics
set key outside right top
set style fill solid 0.8 noborder
n = words(configs)
set boxwidth 0.8 / n
set xrange [0.4:5.6]
set yrange [0:*]
set xtics ('LF' 1, 'RF' 2, 'LH' 3, 'RH' 4, 'all legs' 5)
set lmargin 12
set rmargin 14
leg(s) = (s eq 'LF') ? 1 : (s eq 'RF') ? 2 : (s eq 'LH') ? 3 : (s eq 'RH') ? 4 : 5
x(s, i) = leg(s) + (i - (n + 1) / 2.0) * 0.8 / n
is(i) = (strcol(2) eq word(configs, i))
set ylabel 'RMS prediction error [mm]'
plot for [i = 1:n] csv skip 1 using (is(i) ? x(strcol(4), i) : NaN):(1e3 * column(6)) with boxes lc i title word(configs, i)
set ylabel 'max prediction error [mm]'
plot for [i = 1:n] csv skip 1 using (is(i) ? x(strcol(4), i) : NaN):(1e3 * column(7)) with boxes lc i title word(configs, i)
unset multiplot
