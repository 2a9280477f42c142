# A 1-D sweep: a metric against the first swept key, one panel per group (scenario/robot/
# controller), one line per combination of the other keys, with the min-max band over seeds.
# Variables: csv (sweep_points.csv), gcol, scol (group and series columns), groups, series
# (their labels), xcol, ycol, locol, hicol (columns), logx (1: log x axis), xlabel, ylabel,
# title, out (PNG).
set datafile separator ','
n = words(groups)
cols = (n > 1) ? 2 : 1
rows = int((n + cols - 1) / cols)
set terminal pngcairo size (cols == 1 ? 900 : 1400), 140 + 380 * rows font 'Sans,10' noenhanced
set output out
set multiplot layout rows, cols title title
set grid
set key top left font ',8' opaque
set offsets graph 0.03, graph 0.03, graph 0.05, graph 0.05
if (logx + 0 == 1) { set logscale x }
set xlabel xlabel
set ylabel ylabel
in(g, s) = (strcol(gcol + 0) eq g && strcol(scol + 0) eq s)
do for [p = 1:n] {
  g = word(groups, p)
  set title g
  plot for [s = 1:words(series)] csv skip 1 \
         using (in(g, word(series, s)) ? column(xcol + 0) : NaN):(column(locol + 0)):(column(hicol + 0)) \
         with filledcurves lc s fs transparent solid 0.15 noborder notitle, \
       for [s = 1:words(series)] csv skip 1 \
         using (in(g, word(series, s)) ? column(xcol + 0) : NaN):(column(ycol + 0)) \
         with linespoints lw 1.8 pt 7 ps 0.8 lc s title word(series, s)
}
unset multiplot
