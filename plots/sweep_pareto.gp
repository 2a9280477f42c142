# Compute against tracking: each point's MPC solve time p99 (mean over seeds) against its
# RMS velocity error, one colour per group (scenario/robot/controller), points labelled by
# their swept values; fallen points (fall rate > 0) drawn hollow.
# Variables: csv (sweep_pareto.csv: point, group, label, ..., p99, rms_verr, fall_rate as its
# last three columns), groups, title, out (PNG).
set datafile separator ','
set terminal pngcairo size 1300,900 font 'Sans,10' noenhanced
set output out
set title title
set grid
set logscale x
set xlabel 'MPC build + solve time, p99 [s] (this machine)'
set ylabel 'RMS velocity error [m/s]'
set key outside right top
stats csv skip 1 nooutput
nc = STATS_columns
in(g) = (strcol(2) eq g)
plot for [p = 1:words(groups)] csv skip 1 \
       using (in(word(groups, p)) && column(nc) == 0 ? column(nc - 2) : NaN):(column(nc - 1)) \
       with points pt 7 ps 1.3 lc p title word(groups, p), \
     for [p = 1:words(groups)] csv skip 1 \
       using (in(word(groups, p)) && column(nc) > 0 ? column(nc - 2) : NaN):(column(nc - 1)) \
       with points pt 6 ps 1.3 lc p notitle, \
     for [p = 1:words(groups)] csv skip 1 \
       using (in(word(groups, p)) ? column(nc - 2) : NaN):(column(nc - 1)):3 \
       with labels offset 0.6, 0.5 left font ',7' tc lt p notitle
