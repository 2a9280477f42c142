# The compensation study's decomposition of the trunk disturbance (analysis/disturbance.hpp):
# per configuration (separate runs) the RMS of the residual that moves the trunk away from
# its controller's wrench and of the links it is made of: what the distribution did not
# realise (e_map), the stance leg impedance's share (w_li), the compensation against the
# legs' actual reaction (e_ic), the plant's own share (e_plant), with the legs' reaction
# w_l_a for scale. Left: horizontal force |f_xy|; right: roll/pitch moment |m_xy|; one row
# per robot.
# Variables: csv (compensation_summary.csv), robots (names), cols (1-based fx columns of
# residual e_map w_li e_ic e_plant w_l_a), title, out (PNG).
set datafile separator ','
set terminal pngcairo size 1500,460 * words(robots) + 60 font 'Sans,10' noenhanced
set output out
n = words(robots)
set multiplot layout n, 2 title title
set grid ytics
set style fill solid 0.85 noborder
nb = words(cols)
bw = 0.8 / nb
set boxwidth bw
set xrange [0.4:8.6]
set xtics ("C1" 1, "C2" 2, "C3" 3, "C4" 4, "C5" 5, "C6" 6, "C7" 7, "C8" 8)
set xlabel 'C1-C3: PD + mapper (C2, C3 with IC), C4-C6: MPC + mapper (C4, C5 with IC), C7: MPC + WBC, C8: PD + WBC' font 'Sans,9'
set yrange [0:*]
set key outside right top
set bmargin 3.5
names = "residual e_map w_li e_ic e_plant w_l_a"
cfg(s) = int(substr(s, 2, 2))
x(s, j) = cfg(s) + (j - (nb + 1) / 2.0) * bw
sep(i) = (strcol(1) eq word(robots, i) && strcol(2) eq 'separate')
c(j) = int(word(cols, j))
fxy(j) = sqrt(column(c(j))**2 + column(c(j) + 1)**2)
mxy(j) = sqrt(column(c(j) + 3)**2 + column(c(j) + 4)**2)
do for [i = 1:n] {
  set ylabel word(robots, i) . ': RMS |f_xy| [N]'
  plot for [j = 1:nb] csv skip 1 using (sep(i) ? x(strcol(3), j) : NaN):(fxy(j)) with boxes lc j title word(names, j)
  set ylabel word(robots, i) . ': RMS |m_xy| [N m]'
  plot for [j = 1:nb] csv skip 1 using (sep(i) ? x(strcol(3), j) : NaN):(mxy(j)) with boxes lc j title word(names, j)
}
unset multiplot
