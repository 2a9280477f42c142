# Terrain study: trunk progress x, its height above the start ground and pitch of every
# trial (robot, configuration, trial), so falls show where they happened on the course.
# Variables: csvs, names (labels), title, out (PNG).
#   gnuplot -e "csvs='a.csv b.csv'; names='hyq_C1_0 hyq_C5_0'; title='terrain'; out='t.png'" plots/terrain.gp
set datafile separator ','
set terminal pngcairo size 1200,1000 font 'Sans,11' noenhanced
set output out
set multiplot layout 3, 1 title title
set grid
set key outside right top
set xlabel 't [s]'
set ylabel 'trunk x [m]'
plot for [i=1:words(csvs)] word(csvs, i) using 't[s]':'x[m]' with lines lw 1.5 title word(names, i)
set ylabel 'trunk z [m]'
plot for [i=1:words(csvs)] word(csvs, i) using 't[s]':'z[m]' with lines lw 1.5 title word(names, i)
set ylabel 'pitch [deg]'
plot for [i=1:words(csvs)] word(csvs, i) using 't[s]':(column('pitch[rad]')*180/pi) with lines lw 1.5 title word(names, i)
unset multiplot
