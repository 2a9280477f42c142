# Rollout overview: velocity error, roll, pitch and trunk height over time.
# Variables: csv = rollout CSV, title = plot title, pushes = push start times [s]
# (space separated, may be empty), out = PNG path.
#   gnuplot -e "csv='out/rollout.csv'; title='hyqreal C1'; pushes='2 4'; out='r.png'" plots/rollout.gp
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
