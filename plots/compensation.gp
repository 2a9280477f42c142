# Velocity error |v_cmd - v| over time for several configurations of one robot.
# Variables: csvs (space-separated rollout CSVs), names (labels), title, out (PNG).
#   gnuplot -e "csvs='out/hyq_C1_rollout.csv out/hyq_C5_rollout.csv'; names='C1 C5'; title='hyq'; out='c.png'" plots/compensation.gp
set datafile separator ','
set terminal pngcairo size 1200,700 font 'Sans,11'
set output out
set title title
set grid
set key outside right top
set xlabel 't [s]'
set ylabel '|v_{cmd} - v| [m/s]'
plot for [i=1:words(csvs)] word(csvs, i) using 't[s]':'verr[m/s]' with lines lw 1.5 title word(names, i)
