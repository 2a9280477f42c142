# Uncertainty margin trade-off (cf. thesis Fig. 4.8): feasible footholds per heightmap
# against the margin (mean, median, the 25-75 % band and the 10 / 90 % quantiles), and the share of maps
# without any feasible foothold; the margin required by the prediction errors is marked.
# Variables: csv (margin.csv), req (required margin [cells], -1 if none), title, out (PNG).
#   gnuplot -e "csv='out/margin.csv'; req='4'; title='hyq LF'; out='m.png'" plots/margin.gp
set datafile separator ','
set terminal pngcairo size 1000,800 font 'Sans,11'
set output out
set multiplot layout 2, 1 title title
set grid
set key top right
set xlabel 'uncertainty margin [cells]'
r = req + 0
if (r >= 0) { set arrow 1 from first r, graph 0 to first r, graph 1 nohead lc 'red' dt 2 lw 2 }
set ylabel 'feasible footholds per map [-]'
set yrange [0:*]
plot csv using 'margin[cells]':'p25_feasible[-]':'p75_feasible[-]' with filledcurves fc rgb '#c8dcf0' title '25-75 %', \
     '' using 'margin[cells]':'p10_feasible[-]' with lines lw 1 dt 3 lc rgb '#1060c0' title '10 %', \
     '' using 'margin[cells]':'p90_feasible[-]' with lines lw 1 dt 3 lc rgb '#1060c0' title '90 %', \
     '' using 'margin[cells]':'mean_feasible[-]' with linespoints lw 2 pt 7 lc rgb '#1060c0' title 'mean', \
     '' using 'margin[cells]':'median_feasible[-]' with linespoints lw 1 pt 6 dt 2 lc rgb 'black' title 'median'
set ylabel 'maps without a feasible foothold [%]'
set yrange [0:*]
plot csv using 'margin[cells]':(100*column('no_feasible_fraction[-]')) with linespoints lw 2 pt 7 lc rgb '#c03020' notitle
unset multiplot
