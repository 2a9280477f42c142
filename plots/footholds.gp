# Foothold evaluation of one heightmap (cf. thesis Fig. 4.7): left the heightmap, right the
# evaluation over it: feasible footholds (yellow discs), discarded ones as crosses by reason
# (light blue: roughness and margin; red: kinematic limits or shin collision; black star:
# foot frontal collision), the nominal (red disc) and the optimal foothold (green disc).
# Columns run along the heading x, rows along y.
# Variables: csv (footholds.csv), title, out (PNG).
#   gnuplot -e "csv='out/footholds.csv'; title='hyq LF'; out='f.png'" plots/footholds.gp
set datafile separator ','
set terminal pngcairo size 1300,620 font 'Sans,11'
set output out
set multiplot layout 1, 2 title title
set size ratio -1
set xrange [-0.5:14.5]
set yrange [-0.5:14.5]
set xlabel 'column (x, heading) [-]'
set ylabel 'row (y) [-]'
set cblabel 'height [m]'
set palette gray
set title 'heightmap'
plot csv using 'col[-]':'row[-]':'height[m]' with image notitle
set title 'evaluation'
set key outside bottom center horizontal
bit(v, b) = int(v) / (2**b) % 2
plot csv using 'col[-]':'row[-]':'height[m]' with image notitle, \
     '' using 'col[-]':(column('feasible[-]') > 0 ? column('row[-]') : NaN) with points pt 7 ps 1.4 lc rgb '#f0d000' title 'feasible', \
     '' using 'col[-]':(bit(column('reasons[-]'), 0) ? column('row[-]') : NaN) with points pt 2 ps 1.3 lw 2 lc rgb '#40b0ff' title 'roughness', \
     '' using 'col[-]':((bit(column('reasons[-]'), 1) || bit(column('reasons[-]'), 3)) ? column('row[-]') : NaN) with points pt 2 ps 0.9 lw 2 lc rgb '#e02020' title 'kinematics / shin', \
     '' using 'col[-]':(bit(column('reasons[-]'), 2) ? column('row[-]') : NaN) with points pt 3 ps 0.8 lw 2 lc rgb 'black' title 'foot collision', \
     '' using 'col[-]':(column('nominal[-]') > 0 ? column('row[-]') : NaN) with points pt 7 ps 2.2 lc rgb '#e02020' title 'nominal', \
     '' using 'col[-]':(column('optimal[-]') > 0 ? column('row[-]') : NaN) with points pt 7 ps 2.6 lc rgb '#20c020' title 'optimal'
unset multiplot
