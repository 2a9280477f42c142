# Model-mismatch study over time: velocity error, roll and pitch of configurations on the full
# plant and on the reduced (single rigid body) plant, with push starts marked.
# Variables: csvs (rollout CSVs in pairs: full, reduced), names (labels), pushes (start times
# [s], may be empty), title, out (PNG). Colour = configuration, solid = full, dashed = reduced.
#   gnuplot -e "csvs='a_full.csv a_srb.csv'; names='C1_full C1_srb'; pushes='3 5'; title='t'; out='m.png'" plots/mismatch.gp
set datafile separator ','
set terminal pngcairo size 1200,1000 font 'Sans,11' noenhanced
set output out
set multiplot layout 3, 1 title title
set grid
set key outside right top
do for [i=1:words(pushes)] {
  set arrow i from first word(pushes, i)+0, graph 0 to first word(pushes, i)+0, graph 1 nohead lc 'red' dt 3
}
xmin = 1e30
xmax = -1e30
do for [i=1:words(csvs)] {
  stats word(csvs, i) using 1 nooutput
  xmin = STATS_min < xmin ? STATS_min : xmin
  xmax = STATS_max > xmax ? STATS_max : xmax
}
set xrange [xmin:xmax]
set lmargin 12
set rmargin 16
set format x ''
unset xlabel
colour(i) = (i + 1) / 2
dash(i) = (i % 2 == 1) ? 1 : 2
set ylabel '|v_cmd - v| [m/s]'
plot for [i=1:words(csvs)] word(csvs, i) using 't[s]':'verr[m/s]' with lines lw 1.5 lc colour(i) dt dash(i) title word(names, i)
set ylabel 'roll [deg]'
plot for [i=1:words(csvs)] word(csvs, i) using 't[s]':(column('roll[rad]')*180/pi) with lines lw 1.5 lc colour(i) dt dash(i) title word(names, i)
set ylabel 'pitch [deg]'
set format x '%g'
set xlabel 't [s]'
plot for [i=1:words(csvs)] word(csvs, i) using 't[s]':(column('pitch[rad]')*180/pi) with lines lw 1.5 lc colour(i) dt dash(i) title word(names, i)
unset multiplot
