# Leg-inertia wrench w_l = M_ua qdd_d over time, one column of panels per robot.
# Variables (gnuplot -e): csvs = space-separated CSV files, names = robot names,
# out = PNG path. Columns are found by their header names.
#   gnuplot -e "csvs='out/leg_inertia_hyq.csv out/leg_inertia_hyqreal.csv'; names='hyq hyqreal'; out='w_l.png'" plots/leg_inertia.gp
set datafile separator ','
set terminal pngcairo size 1400,900 font 'Sans,11'
set output out
n = words(csvs)
set multiplot layout 2, n title 'Leg-inertia wrench w_l = M_{ua} qdd_d (World axes, about the CoM)'
set grid
set key outside right top
do for [i=1:n] {
  f = word(csvs, i)
  set title word(names, i).': force'
  set xlabel 't [s]'
  set ylabel 'F [N]'
  plot f using 't[s]':'wl_fx[N]' with lines lw 2 title 'F_x', \
       '' using 't[s]':'wl_fy[N]' with lines lw 2 title 'F_y', \
       '' using 't[s]':'wl_fz[N]' with lines lw 2 title 'F_z', \
       '' using 't[s]':'wl_force_norm[N]' with lines lw 1 dt 2 lc 'black' title '|F|'
}
do for [i=1:n] {
  f = word(csvs, i)
  set title word(names, i).': moment about the CoM'
  set xlabel 't [s]'
  set ylabel 'M [N m]'
  plot f using 't[s]':'wl_mx[N*m]' with lines lw 2 title 'M_x', \
       '' using 't[s]':'wl_my[N*m]' with lines lw 2 title 'M_y', \
       '' using 't[s]':'wl_mz[N*m]' with lines lw 2 title 'M_z', \
       '' using 't[s]':'wl_moment_norm[N*m]' with lines lw 1 dt 2 lc 'black' title '|M|'
}
unset multiplot
