# One MPC solve against what happened (thesis Fig. 5.4): the solve's reference and predicted
# CoM trajectory over its horizon, and the realised CoM and attitude of the run over the same
# time. Variables: csv = mpc.csv of `trotlab rollout --mpc-log`, rollout = the run's
# rollout.csv, solve = time [s]: the first solve at or after it is shown, title, out = PNG.
#   gnuplot -e "csv='out/mpc/mpc.csv'; rollout='out/mpc/rollout.csv'; solve=3.0; title='hyqreal C5'; out='mpc.png'" plots/mpc_prediction.gp
set datafile separator ','
set terminal pngcairo size 1200,1100 font 'Sans,11' noenhanced
set output out
if (!exists("title")) title = 'MPC'
if (!exists("solve")) solve = 0
# The chosen solve: the smallest solve time >= solve, and its horizon's end.
stats csv using (column('solve_t[s]') >= solve - 1e-9 ? column('solve_t[s]') : 1/0) nooutput
S = STATS_min
stats csv using (abs(column('solve_t[s]') - S) < 1e-7 ? column('t[s]') : 1/0) nooutput
T1 = STATS_max
pad = 0.25 * (T1 - S)
set xrange [S - pad : T1 + pad]
sel(c) = abs(column('solve_t[s]') - S) < 1e-7 ? column(c) : 1/0
win(c) = (column('t[s]') >= S - pad && column('t[s]') <= T1 + pad) ? column(c) : 1/0
set multiplot layout 4, 1 title sprintf('%s: MPC solve at t = %.3f s (horizon to %.3f s) against the realised trajectory', title, S, T1)
set grid
set key outside right top
set lmargin 12
set rmargin 20
set arrow 1 from first S, graph 0 to first S, graph 1 nohead lc 'gray40' dt 2
set format x ''
set ylabel 'CoM x [m]'
plot csv using (sel('t[s]')):(sel('ref_x[m]')) with lines lw 2 lc 'gray60' title 'reference', \
     '' using (sel('t[s]')):(sel('pred_x[m]')) with linespoints pt 7 ps 0.6 lw 1.5 lc rgb '#1f77b4' title 'prediction', \
     rollout using 't[s]':(win('com_x[m]')) with lines lw 2 lc 'black' title 'realised'
set ylabel 'CoM z [m]'
plot csv using (sel('t[s]')):(sel('ref_z[m]')) with lines lw 2 lc 'gray60' title 'reference', \
     '' using (sel('t[s]')):(sel('pred_z[m]')) with linespoints pt 7 ps 0.6 lw 1.5 lc rgb '#1f77b4' title 'prediction', \
     rollout using 't[s]':(win('com_z[m]')) with lines lw 2 lc 'black' title 'realised'
set ylabel 'pitch [deg]'
plot csv using (sel('t[s]')):(sel('ref_pitch[rad]')*180/pi) with lines lw 2 lc 'gray60' title 'reference', \
     '' using (sel('t[s]')):(sel('pred_pitch[rad]')*180/pi) with linespoints pt 7 ps 0.6 lw 1.5 lc rgb '#1f77b4' title 'prediction', \
     rollout using 't[s]':(win('pitch[rad]')*180/pi) with lines lw 2 lc 'black' title 'realised'
set ylabel 'roll [deg]'
set format x '%g'
set xlabel 't [s]'
plot csv using (sel('t[s]')):(sel('ref_roll[rad]')*180/pi) with lines lw 2 lc 'gray60' title 'reference', \
     '' using (sel('t[s]')):(sel('pred_roll[rad]')*180/pi) with linespoints pt 7 ps 0.6 lw 1.5 lc rgb '#1f77b4' title 'prediction', \
     rollout using 't[s]':(win('roll[rad]')*180/pi) with lines lw 2 lc 'black' title 'realised'
unset multiplot
