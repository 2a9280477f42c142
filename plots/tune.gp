# A tuning: each evaluation's objective and the best so far, and the parameters' path in
# normalised coordinates (0 = min, 1 = max, on the parameter's own scale).
# Variables: csv (tune_log.csv: eval, objective, best, feasible, nparams values, nparams u),
# nparams, title, out (PNG).
set datafile separator ','
set terminal pngcairo size 1200,900 font 'Sans,10' noenhanced
set output out
set multiplot layout 2, 1 title title
set grid
set key top right font ',9'
set xlabel 'evaluation'
set ylabel 'objective [-] (1 = the initial point)'
plot csv skip 1 using 1:2 with points pt 7 ps 0.6 lc rgb '#888888' title 'evaluation', \
     '' skip 1 using 1:3 with steps lw 2 lc rgb '#d7191c' title 'best so far'
set ylabel 'parameter (normalised)'
set yrange [-0.05:1.05]
set key outside right top
n = nparams + 0
plot for [i = 1:n] csv using 1:(column(4 + n + i)) with linespoints lw 1.2 pt 7 ps 0.4 title columnheader(4 + n + i)
unset multiplot
