# A 1-D sweep: a metric against the first swept key. With one line per group (nothing else
# swept) every group (scenario/robot/controller) is a line of one panel; otherwise one
# panel per group and one line per combination of the other axes' values. Shaded: the
# min-max band over seeds (locol, hicol; equal to ycol for rates).
# Variables: csv (sweep_points.csv), gcol, scol (group and series columns), groups, series
# (their labels), xcol, ycol, locol, hicol (columns), logx (1: log x axis), xlabel, ylabel,
# title, out (PNG).
set datafile separator ','
ng = words(groups)
ns = words(series)
single = (ns == 1)
n = single ? 1 : ng
cols = (n > 1) ? 2 : 1
rows = int((n + cols - 1) / cols)
set terminal pngcairo size (cols == 1 ? 1000 : 1400), 140 + (single ? 560 : 380 * rows) font 'Sans,10' noenhanced
set output out
set multiplot layout rows, cols title title
set grid
set key top left font ',9' opaque
set offsets graph 0.03, graph 0.03, graph 0.05, graph 0.05
if (logx + 0 == 1) { set logscale x }
set xlabel xlabel
set ylabel ylabel
in(g, s) = (strcol(gcol + 0) eq g && strcol(scol + 0) eq s)
if (single) {
  unset title
  plot for [p = 1:ng] csv skip 1 \
         using (in(word(groups, p), word(series, 1)) ? column(xcol + 0) : NaN):(column(locol + 0)):(column(hicol + 0)) \
         with filledcurves lc p fs transparent solid 0.12 noborder notitle, \
       for [p = 1:ng] csv skip 1 \
         using (in(word(groups, p), word(series, 1)) ? column(xcol + 0) : NaN):(column(ycol + 0)) \
         with linespoints lw 2 pt 7 ps 1.0 lc p title word(groups, p)
} else {
  do for [p = 1:ng] {
    g = word(groups, p)
    set title g
    plot for [s = 1:ns] csv skip 1 \
           using (in(g, word(series, s)) ? column(xcol + 0) : NaN):(column(locol + 0)):(column(hicol + 0)) \
           with filledcurves lc s fs transparent solid 0.15 noborder notitle, \
         for [s = 1:ns] csv skip 1 \
           using (in(g, word(series, s)) ? column(xcol + 0) : NaN):(column(ycol + 0)) \
           with linespoints lw 1.8 pt 7 ps 0.8 lc s title word(series, s)
  }
}
unset multiplot
