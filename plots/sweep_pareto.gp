# Compute against tracking: each point's MPC solve time p99 (mean over seeds) against its
# RMS velocity error, one colour per group (scenario/robot/controller). Points on the
# group's Pareto front (not fallen, not beaten in both) are filled, joined and labelled by
# their swept values; the others are small dots; fallen points are crosses.
# Variables: csv (sweep_pareto.csv: point, group, label, ..., p99, rms_verr, fall_rate, front
# as its last four columns), groups, title, out (PNG).
set datafile separator ','
set terminal pngcairo size 1400,900 font 'Sans,10' noenhanced
set output out
set title title
set grid
set logscale x
set xlabel 'MPC build + solve time, p99 [ms] (this machine)'
set format x '%g'
set ylabel 'RMS velocity error [m/s]'
set key outside right top
stats csv skip 1 nooutput
nc = STATS_columns
in(g) = (strcol(2) eq g)
front(g) = in(g) && column(nc) == 1
plot for [p = 1:words(groups)] csv skip 1 \
       using (front(word(groups, p)) ? 1e3 * column(nc - 3) : NaN):(column(nc - 2)) smooth unique \
       with lines lw 1.5 lc p notitle, \
     for [p = 1:words(groups)] csv skip 1 \
       using (front(word(groups, p)) ? 1e3 * column(nc - 3) : NaN):(column(nc - 2)) \
       with points pt 7 ps 1.4 lc p title word(groups, p).' (front)', \
     for [p = 1:words(groups)] csv skip 1 \
       using (in(word(groups, p)) && column(nc) == 0 && column(nc - 1) == 0 ? 1e3 * column(nc - 3) : NaN):(column(nc - 2)) \
       with points pt 7 ps 0.5 lc p notitle, \
     for [p = 1:words(groups)] csv skip 1 \
       using (in(word(groups, p)) && column(nc - 1) > 0 ? 1e3 * column(nc - 3) : NaN):(column(nc - 2)) \
       with points pt 2 ps 1.0 lc p notitle, \
     for [p = 1:words(groups)] csv skip 1 \
       using (front(word(groups, p)) ? 1e3 * column(nc - 3) : NaN):(column(nc - 2)):3 \
       with labels offset 0.6, 0.6 left font ',8' tc lt p notitle
