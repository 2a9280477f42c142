# A 2-D sweep: a metric (mean over seeds) as a heatmap over the two swept keys, one panel
# per group (scenario/robot/controller); cells on the grid's index, labelled by value.
# Variables: csv (sweep_points.csv, its first column the point index), gcol (group column),
# groups, zcol (metric column), pix, piy (each point's grid indices), xvals, yvals (the
# keys' values, in grid order: the tic labels), xlabel, ylabel, zlabel, title, out (PNG).
set datafile separator ','
n = words(groups)
cols = (n > 1) ? 2 : 1
rows = int((n + cols - 1) / cols)
set terminal pngcairo size (cols == 1 ? 800 : 1400), 140 + 480 * rows font 'Sans,10' noenhanced
set output out
set multiplot layout rows, cols title title
ix(p) = word(pix, int(p) + 1) + 0
iy(p) = word(piy, int(p) + 1) + 0
set xtics () ; set ytics ()
do for [i = 1:words(xvals)] { set xtics add (word(xvals, i) i - 1) }
do for [i = 1:words(yvals)] { set ytics add (word(yvals, i) i - 1) }
set xrange [-0.5:words(xvals) - 0.5]
set yrange [-0.5:words(yvals) - 0.5]
set xlabel xlabel
set ylabel ylabel
set cblabel zlabel
set palette defined (0 '#2c7bb6', 0.5 '#ffffbf', 1 '#d7191c')
set view map
do for [p = 1:n] {
  g = word(groups, p)
  set title g
  plot csv skip 1 using (strcol(gcol + 0) eq g ? ix(column(1)) : NaN):(iy(column(1))):(column(zcol + 0)) \
         with image notitle, \
       '' skip 1 using (strcol(gcol + 0) eq g ? ix(column(1)) : NaN):(iy(column(1))):(sprintf('%.3g', column(zcol + 0))) \
         with labels font ',8' notitle
}
unset multiplot
