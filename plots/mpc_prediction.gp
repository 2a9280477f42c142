# MPC reference and prediction of the CoM height and x over the horizon for each solve
# (thesis Fig. 5.4). Variables: csv = mpc.csv of `trotlab rollout --mpc-log`, out = PNG.
#   gnuplot -e "csv='out/mpc/mpc.csv'; out='mpc.png'" plots/mpc_prediction.gp
set datafile separator ','
set terminal pngcairo size 1200,800 font 'Sans,11'
set output out
set multiplot layout 2, 1 title 'MPC: CoM reference (lines) and predicted trajectory (points) of every solve'
set grid
set xlabel 't [s]'
set ylabel 'x [m]'
plot csv using 't[s]':'ref_x[m]' with lines lc 'gray' title 'reference', \
     '' using 't[s]':'pred_x[m]' with points pt 7 ps 0.3 lc 'blue' title 'prediction'
set ylabel 'z [m]'
plot csv using 't[s]':'ref_z[m]' with lines lc 'gray' title 'reference', \
     '' using 't[s]':'pred_z[m]' with points pt 7 ps 0.3 lc 'blue' title 'prediction'
unset multiplot
