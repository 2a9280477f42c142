# Rollout overview: velocity error, roll, pitch and trunk height over time, with the pushes
# (red, dashed) and a fall (black, with its time) marked; the panels share one time axis.
# Variables: csv = rollout CSV, title = plot title (with the run's status), pushes = push
# start times [s] (space separated, may be empty), fall = when it fell or diverged [s] (""
# if it did not), out = PNG path.
#   gnuplot -e "csv='out/rollout.csv'; title='hyqreal C1: ok'; pushes='2 4'; fall=''; out='r.png'" plots/rollout.gp
set datafile separator ','
set terminal pngcairo size 1200,1000 font 'Sans,11'
set output out
set multiplot layout 4, 1 title title
set grid
set key outside right top
set xlabel 't [s]'
do for [i=1:words(pushes)] {
  set arrow i from first word(pushes, i)+0, graph 0 to first word(pushes, i)+0, graph 1 nohead lc 'red' dt 2
}
if (exists("fall") && strlen(fall) > 0) {
  set arrow 100 from first fall+0, graph 0 to first fall+0, graph 1 nohead lc 'black' lw 2
  set label 100 'fell' at first fall+0, graph 0.9 right offset -0.5, 0 tc 'black'
}
# One x range for every panel, and margins that do not move with the tic labels.
stats csv using 1 nooutput
set xrange [STATS_min:STATS_max]
set lmargin 12
set rmargin 16
set ylabel 'v error [m/s]'
plot csv using 't[s]':'verr_x_H[m/s]' with lines lw 1.5 title 'e_{vx}', \
     '' using 't[s]':'verr_y_H[m/s]' with lines lw 1.5 title 'e_{vy}'
set ylabel 'roll [deg]'
plot csv using 't[s]':(column('roll[rad]')*180/pi) with lines lw 1.5 title 'roll'
set ylabel 'pitch [deg]'
plot csv using 't[s]':(column('pitch[rad]')*180/pi) with lines lw 1.5 title 'pitch'
set ylabel 'height [m]'
plot csv using 't[s]':'z[m]' with lines lw 1.5 title 'trunk z'
unset multiplot
