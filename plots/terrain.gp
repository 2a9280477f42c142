# Terrain study: every trial (robot, configuration, trial) over the course. Top: a top view
# (x-y) of the trunk paths over the terrain's heights; middle: trunk z over x above the ground
# profile along the start line; bottom: pitch over x. The finish line is marked. Colour =
# robot and configuration, dash pattern = trial.
# Variables: csvs, names (labels), colors, dashes (style indices per run), profile =
# terrain_profile.csv, map = terrain_map.csv, finish = finish line x [m] ("" if none),
# title, out (PNG).
#   gnuplot -e "csvs='a.csv b.csv'; names='hyq_C1_0 hyq_C5_0'; colors='1 2'; dashes='1 1'; profile='terrain_profile.csv'; map='terrain_map.csv'; finish='5'; title='terrain'; out='t.png'" plots/terrain.gp
set datafile separator ','
set terminal pngcairo size 1300,1300 font 'Sans,11' noenhanced
set output out
if (!exists("colors")) colors = ''
if (!exists("dashes")) dashes = ''
if (!exists("finish")) finish = ''
palette8 = '#1f77b4 #d62728 #2ca02c #ff7f0e #9467bd #8c564b #e377c2 #17becf'
col(i) = (words(colors) >= i ? word(palette8, 1 + (word(colors, i) - 1) % 8) : word(palette8, 1 + (i - 1) % 8))
dsh(i) = (words(dashes) >= i ? word(dashes, i) + 0 : 1)
stats profile using 'x[m]' nooutput
set xrange [STATS_min:STATS_max]
set lmargin 12
set rmargin 24
set multiplot title title
set grid front
set key outside right top
if (strlen(finish) > 0) {
  set arrow 1 from first finish+0, graph 0 to first finish+0, graph 1 nohead lc 'black' lw 2 front
  set label 1 'finish' at first finish+0, graph 1.03 center front
}
# Top view: the terrain heights as an image, the trunk paths on top.
set size 1, 0.42
set origin 0, 0.56
set ylabel 'y [m]'
set format x ''
set palette defined (0 '#f2f2ec', 1 '#8d6e48')
set cbrange [*:*]
set colorbox user horizontal origin 0.84, 0.66 size 0.12, 0.012
set cblabel 'ground z [m]'
plot map using 'x[m]':'y[m]':'ground_z[m]' with image notitle, \
     for [i=1:words(csvs)] word(csvs, i) using 'x[m]':'y[m]' with lines lw 1.6 lc rgb col(i) dt dsh(i) title word(names, i)
unset colorbox
unset label 1
# Side view: trunk height over the ground profile.
set size 1, 0.30
set origin 0, 0.28
set ylabel 'z [m]'
stats profile using 'ground_z[m]' nooutput
gmin = STATS_min - 0.05
set yrange [gmin:*]
plot profile using 'x[m]':'ground_z[m]' with filledcurves y=gmin lc rgb '#c8b89a' title 'ground on the start line', \
     for [i=1:words(csvs)] word(csvs, i) using 'x[m]':'z[m]' with lines lw 1.6 lc rgb col(i) dt dsh(i) notitle
set size 1, 0.28
set origin 0, 0.0
set ylabel 'pitch [deg]'
set yrange [*:*]
set format x '%g'
set xlabel 'x [m]'
plot for [i=1:words(csvs)] word(csvs, i) using 'x[m]':(column('pitch[rad]')*180/pi) with lines lw 1.6 lc rgb col(i) dt dsh(i) notitle
unset multiplot
