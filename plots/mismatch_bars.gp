# Model-mismatch study's answer: per robot (rows), the RMS velocity error and the RMS attitude
# error (roll and pitch combined) of each configuration on the full plant and on the reduced
# (single rigid body) plant, flat trot and under pushes; the label over each pair is the share
# of the full plant's error that the reduced plant removes.
# Variables: csv (mismatch_share.csv), robots (names), configs (configuration names), title,
# out (PNG).
set datafile separator ','
set terminal pngcairo size 1300,480*words(robots)+80 font 'Sans,11' noenhanced
set output out
set multiplot layout words(robots), 2 title title
set grid ytics
set key inside left top vertical maxrows 2 width -2 samplen 2
set style fill solid 0.85 noborder
nc = words(configs)
set xrange [0.4:nc+0.6]
set xtics 1
set xtics format ''
do for [k=1:nc] { set xtics add (word(configs, k) k) }
set yrange [0:*]
set offsets 0, 0, graph 0.22, 0
set lmargin 10
set rmargin 3
idx(s) = sum [k=1:nc] (word(configs, k) eq s ? k : 0)
# Four bars per configuration: flat full, flat reduced, pushes full, pushes reduced.
w = 0.2
x(s, j) = idx(s) + (j - 2.5) * w
set boxwidth w
sel(r, sc) = (strcol(1) eq r && strcol(3) eq sc)
do for [i=1:words(robots)] {
  r = word(robots, i)
  set ylabel sprintf('%s: RMS velocity error [m/s]', r)
  plot csv skip 1 using (sel(r, 'flat') ? x(strcol(2), 1) : NaN):6 with boxes lc rgb '#1f5fa8' title 'flat, full', \
       '' skip 1 using (sel(r, 'flat') ? x(strcol(2), 2) : NaN):7 with boxes lc rgb '#8fb8e8' title 'flat, reduced', \
       '' skip 1 using (sel(r, 'pushes') ? x(strcol(2), 3) : NaN):6 with boxes lc rgb '#c05a00' title 'pushes, full', \
       '' skip 1 using (sel(r, 'pushes') ? x(strcol(2), 4) : NaN):7 with boxes lc rgb '#f0b070' title 'pushes, reduced', \
       '' skip 1 using (sel(r, 'flat') ? idx(strcol(2)) - 1.5 * w : NaN):($6 > $7 ? $6 : $7):(sprintf('%.0f%%', 100 * $8)) with labels offset 0,0.7 font 'Sans,9' notitle, \
       '' skip 1 using (sel(r, 'pushes') ? idx(strcol(2)) + 0.5 * w : NaN):($6 > $7 ? $6 : $7):(sprintf('%.0f%%', 100 * $8)) with labels offset 0,0.7 font 'Sans,9' notitle
  set ylabel sprintf('%s: RMS attitude error [deg]', r)
  plot csv skip 1 using (sel(r, 'flat') ? x(strcol(2), 1) : NaN):($9 * 180 / pi) with boxes lc rgb '#1f5fa8' title 'flat, full', \
       '' skip 1 using (sel(r, 'flat') ? x(strcol(2), 2) : NaN):($10 * 180 / pi) with boxes lc rgb '#8fb8e8' title 'flat, reduced', \
       '' skip 1 using (sel(r, 'pushes') ? x(strcol(2), 3) : NaN):($9 * 180 / pi) with boxes lc rgb '#c05a00' title 'pushes, full', \
       '' skip 1 using (sel(r, 'pushes') ? x(strcol(2), 4) : NaN):($10 * 180 / pi) with boxes lc rgb '#f0b070' title 'pushes, reduced', \
       '' skip 1 using (sel(r, 'flat') ? idx(strcol(2)) - 1.5 * w : NaN):(($9 > $10 ? $9 : $10) * 180 / pi):(sprintf('%.0f%%', 100 * $11)) with labels offset 0,0.7 font 'Sans,9' notitle, \
       '' skip 1 using (sel(r, 'pushes') ? idx(strcol(2)) + 0.5 * w : NaN):(($9 > $10 ? $9 : $10) * 180 / pi):(sprintf('%.0f%%', 100 * $11)) with labels offset 0,0.7 font 'Sans,9' notitle
}
unset multiplot
