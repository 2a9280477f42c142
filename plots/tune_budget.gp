# The budget study: each algorithm's best objective so far against evaluations.
# Variables: csvs (tune_log.csv of each), names (the algorithms), title, out (PNG).
set datafile separator ','
set terminal pngcairo size 1100,700 font 'Sans,11' noenhanced
set output out
set title title
set grid
set key top right
set xlabel 'evaluation'
set ylabel 'best objective so far [-] (1 = the thesis weights)'
plot for [i = 1:words(csvs)] word(csvs, i) skip 1 using 1:3 with steps lw 2 title word(names, i)
