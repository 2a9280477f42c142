# Rollout overview on one time axis: velocity error, roll and pitch, trunk height, the
# vertical ground reaction force of each foot and the gait diagram (actual contact as bars,
# the planned stance as a thin line above), with the pushes (red, dashed), configuration
# switches (blue, labelled) and a fall (black, with its time) marked.
# Variables: csv = rollout CSV, title = plot title (with the run's status), pushes = push
# start times [s] (space separated, may be empty), switches = "TIME NAME ..." pairs (may be
# empty), fall = when it fell or diverged [s] ("" if it did not), out = PNG path.
#   gnuplot -e "csv='out/rollout.csv'; title='hyqreal C1: ok'; pushes='2 4'; switches='3 C2'; fall=''; out='r.png'" plots/rollout.gp
set datafile separator ','
set terminal pngcairo size 1200,1300 font 'Sans,11' noenhanced
set output out
if (!exists("switches")) switches = ''
set multiplot layout 5, 1 title title
set grid
set key outside right top
do for [i=1:words(pushes)] {
  set arrow i from first word(pushes, i)+0, graph 0 to first word(pushes, i)+0, graph 1 nohead lc 'red' dt 2
}
do for [i=1:words(switches)/2] {
  set arrow 200+i from first word(switches, 2*i-1)+0, graph 0 to first word(switches, 2*i-1)+0, graph 1 nohead lc rgb '#2456a4' dt 3 lw 1.5
}
if (exists("fall") && strlen(fall) > 0) {
  set arrow 100 from first fall+0, graph 0 to first fall+0, graph 1 nohead lc 'black' lw 2
}
# One x range for every panel, and margins that do not move with the tic labels.
stats csv using 1 nooutput
# A fall is drawn at the end of the data: a little room after it keeps it off the border.
xpad = (exists("fall") && strlen(fall) > 0) ? 0.03 * (STATS_max - STATS_min) : 0
set xrange [STATS_min:STATS_max + xpad]
set lmargin 12
set rmargin 18
set format x ''
# Switch and fall labels on the first panel only.
do for [i=1:words(switches)/2] {
  set label 200+i word(switches, 2*i) at first word(switches, 2*i-1)+0, graph 0.92 left offset 0.4, 0 tc rgb '#2456a4' front
}
if (exists("fall") && strlen(fall) > 0) {
  set label 100 'fell' at first fall+0, graph 0.9 right offset -0.5, 0 tc 'black'
}
set ylabel 'v error [m/s]'
plot csv using 't[s]':'verr_x_H[m/s]' with lines lw 1.5 title 'e_vx', \
     '' using 't[s]':'verr_y_H[m/s]' with lines lw 1.5 title 'e_vy'
unset label
set ylabel 'attitude [deg]'
plot csv using 't[s]':(column('roll[rad]')*180/pi) with lines lw 1.5 title 'roll', \
     '' using 't[s]':(column('pitch[rad]')*180/pi) with lines lw 1.5 title 'pitch'
set ylabel 'height [m]'
plot csv using 't[s]':'z[m]' with lines lw 1.5 title 'trunk z'
set ylabel 'GRF z [N]'
legs = 'LF RF LH RH'
colors = "#d62728 #2ca02c #1f77b4 #ff7f0e"
plot for [i=1:4] csv using 't[s]':sprintf('grf_%s_z[N]', word(legs, i)) with lines lw 1.2 lc rgb word(colors, i) title word(legs, i)
# Gait diagram: leg i on row 5-i; a thick bar where the foot touches the ground, a thin
# line just above where the controller plans stance.
set ylabel 'contact'
set yrange [0.4:4.7]
set ytics ('RH' 1, 'LH' 2, 'RF' 3, 'LF' 4)
unset grid
set grid xtics
set format x '%g'
set xlabel 't [s]'
plot for [i=1:4] csv using 't[s]':(column(sprintf('contact_%s[-]', word(legs, i))) > 0.5 ? 5-i : 1/0) with lines lw 7 lc rgb word(colors, i) title word(legs, i).' contact', \
     for [i=1:4] csv using 't[s]':(column(sprintf('stance_%s[-]', word(legs, i))) > 0.5 ? 5-i+0.32 : 1/0) with lines lw 1.5 lc 'black' title (i == 1 ? 'planned stance' : '')
unset multiplot
