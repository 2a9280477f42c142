# A sweep over two grid axes: a metric (mean over seeds) as heatmaps, one panel per group
# (scenario/robot/controller) and combination of the other axes' values; cells (boxes) on
# the grid's indices, labelled by value.
# Cells where a run fell are marked "fell"; a colour scale spanning more than a decade is
# logarithmic.
# Variables: csv (sweep_points.csv, its first column the point index), gcol (group column),
# zcol (metric column), fcol (fall-rate column), pix, piy, pser (each point's x index, y index and other-axes
# combination), pgroups, pseries, ptitles (each panel's group, combination and title),
# xvals, yvals (the axes' values in grid order: tic labels), xlabel, ylabel, zlabel, title,
# out (PNG).
set datafile separator ','
n = words(pgroups)
cols = (n > 4) ? 3 : (n > 1 ? 2 : 1)
rows = int((n + cols - 1) / cols)
set terminal pngcairo size (cols == 1 ? 800 : 560 * cols), 120 + 420 * rows font 'Sans,9' noenhanced
set output out
set multiplot layout rows, cols title title
ix(p) = word(pix, int(p) + 1) + 0
iy(p) = word(piy, int(p) + 1) + 0
is(p) = word(pser, int(p) + 1) + 0
set xtics () ; set ytics ()
do for [i = 1:words(xvals)] { set xtics add (word(xvals, i) i - 1) }
do for [i = 1:words(yvals)] { set ytics add (word(yvals, i) i - 1) }
set xrange [-0.5:words(xvals) - 0.5]
set yrange [-0.5:words(yvals) - 0.5]
set xlabel xlabel
set ylabel ylabel
set cblabel zlabel
set palette defined (0 '#2c7bb6', 0.5 '#ffffbf', 1 '#d7191c')
# One colour scale for every panel, so that panels compare.
stats csv skip 1 using (column(zcol + 0)) nooutput
if (STATS_max > STATS_min) { set cbrange [STATS_min:STATS_max] } else { set cbrange [STATS_min - 0.5:STATS_max + 0.5] }
set format cb '%g'
if (STATS_min > 0 && STATS_max > 10 * STATS_min) {
  set logscale cb
  set cbtics ()
  do for [e = floor(log10(STATS_min)):ceil(log10(STATS_max))] {
    set cbtics add (sprintf('%g', 10**e) 10**e, sprintf('%g', 2 * 10**e) 2 * 10**e, sprintf('%g', 5 * 10**e) 5 * 10**e)
  }
}
do for [p = 1:n] {
  g = word(pgroups, p)
  s = word(pseries, p) + 0
  set title word(ptitles, p)
  plot csv skip 1 using (strcol(gcol + 0) eq g && is(column(1)) == s ? ix(column(1)) : NaN):(iy(column(1))):(0.5):(0.5):(column(zcol + 0)) \
         with boxxyerror fs solid 1.0 noborder fc palette notitle, \
       '' skip 1 using (strcol(gcol + 0) eq g && is(column(1)) == s ? ix(column(1)) : NaN):(iy(column(1))):(sprintf('%.3g', column(zcol + 0)).(column(fcol + 0) > 0 ? sprintf("\nfell %.0f%%", 100 * column(fcol + 0)) : '')) \
         with labels font ',7' notitle
}
unset multiplot
