# Push study: desired wrench F_x and pitch moment, velocity error, roll and pitch, for each
# configuration, with the push starts marked; the panels share one time axis.
# Variables: csvs, names (labels), pushes (start times [s]), title, out (PNG).
#   gnuplot -e "csvs='a.csv b.csv'; names='C1 C5'; pushes='3 5 7'; title='push'; out='p.png'" plots/push.gp
set datafile separator ','
set terminal pngcairo size 1200,1200 font 'Sans,11'
set output out
set multiplot layout 5, 1 title title
set grid
set key outside right top
do for [i=1:words(pushes)] {
  set arrow i from first word(pushes, i)+0, graph 0 to first word(pushes, i)+0, graph 1 nohead lc 'red' dt 2
}
# One x range for every panel, and margins that do not move with the tic labels.
xmin = 1e30
xmax = -1e30
do for [i=1:words(csvs)] {
  stats word(csvs, i) using 1 nooutput
  xmin = STATS_min < xmin ? STATS_min : xmin
  xmax = STATS_max > xmax ? STATS_max : xmax
}
set xrange [xmin:xmax]
set lmargin 12
set rmargin 14
set format x ''
unset xlabel
set ylabel 'w_d F_x [N]'
plot for [i=1:words(csvs)] word(csvs, i) using 't[s]':'wd_fx[N]' with lines lw 1.5 title word(names, i)
set ylabel 'w_d M_y [N m]'
plot for [i=1:words(csvs)] word(csvs, i) using 't[s]':'wd_my[N*m]' with lines lw 1.5 title word(names, i)
set ylabel '|v_{cmd} - v| [m/s]'
plot for [i=1:words(csvs)] word(csvs, i) using 't[s]':'verr[m/s]' with lines lw 1.5 title word(names, i)
set ylabel 'roll [deg]'
plot for [i=1:words(csvs)] word(csvs, i) using 't[s]':(column('roll[rad]')*180/pi) with lines lw 1.5 title word(names, i)
set ylabel 'pitch [deg]'
set format x '%g'
set xlabel 't [s]'
plot for [i=1:words(csvs)] word(csvs, i) using 't[s]':(column('pitch[rad]')*180/pi) with lines lw 1.5 title word(names, i)
unset multiplot
