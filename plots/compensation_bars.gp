# The compensation study's answer: RMS velocity error, roll and pitch of each configuration
# C1-C8 (its separate run), one bar per robot.
# Variables: csv (compensation_summary.csv), vcol, rcol, pcol (its rms_verr, rms_roll and
# rms_pitch columns), robots (names), title, out (PNG).
set datafile separator ','
set terminal pngcairo size 1100,1000 font 'Sans,11' noenhanced
set output out
set multiplot layout 3, 1 title title
set grid ytics
set key outside right top
set style fill solid 0.8 noborder
set boxwidth 0.8 / words(robots)
set xrange [0.4:8.6]
set xtics ("C1\nQP+LI+GC" 1, "C2\nQP+LI+GC+IC" 2, "C3\nQP+LI+IC" 3, "C4\nLI+IC+MPC" 4, "C5\nIC+MPC" 5, "C6\nMPC" 6, "C7\nMPC+WBC" 7, "C8\nPD+GC+WBC" 8)
set yrange [0:*]
set lmargin 12
set rmargin 16
set bmargin 3.5
n = words(robots)
cfg(s) = int(substr(s, 2, 2))
x(s, i) = cfg(s) + (i - (n + 1) / 2.0) * 0.8 / n
sep(i) = (strcol(1) eq word(robots, i) && strcol(2) eq 'separate')
set ylabel 'RMS velocity error [m/s]'
plot for [i = 1:n] csv skip 1 using (sep(i) ? x(strcol(3), i) : NaN):(column(vcol + 0)) with boxes lc i title word(robots, i)
set ylabel 'RMS roll [deg]'
plot for [i = 1:n] csv skip 1 using (sep(i) ? x(strcol(3), i) : NaN):(column(rcol + 0) * 180 / pi) with boxes lc i title word(robots, i)
set ylabel 'RMS pitch [deg]'
plot for [i = 1:n] csv skip 1 using (sep(i) ? x(strcol(3), i) : NaN):(column(pcol + 0) * 180 / pi) with boxes lc i title word(robots, i)
unset multiplot
