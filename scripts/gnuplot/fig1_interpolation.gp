# Fig. 1: y = x^2 fitted with SPH (Eq. 3) and CSPM (Eq. 5) from its values at x = 1, 2, ..., 10,
# one panel per smoothing length h (CSV h,x,exact,sph,cspm), the data points as black circles;
# one legend for every panel, below them.
load "scripts/gnuplot/common.gnuplot"
hs = system("tail -n +2 '".in."' | cut -d, -f1 | uniq | tr '\n' ' '")
nh = words(hs)
# one legend for the page, below the panels
dummy = key_add("l", mcolor("exact"), 0, 0, 2, 1, "exact y = x²")
dummy = key_add("p", mcolor("exact"), 6, 1.1, 1.5, 1, "the data")
dummy = key_add("l", mcolor("sph"), 0, 0, 2, 1, "SPH (Eq. 3)")
dummy = key_add("l", mcolor("cspm"), 0, 0, 2, 1, "CSPM (Eq. 5)")
call "scripts/gnuplot/legend.gnuplot" "rows"
grid_nr = (nh + 1) / 2; grid_nc = (nh > 1 ? 2 : 1)
# the title (two lines) and the first panels' titles above, the labels and the legend below
grid_l = 10 * char_w; grid_r = 1 - 2 * char_w; grid_t = 1 - 5 * line_h; grid_b = legend_h + 2.8 * line_h
grid_gx = 12 * char_w; grid_gy = 4.8 * line_h
p = params ne "" ? params : "the data: y at x = 1, 2, …, 10 (Δx = 1); one panel a smoothing length h"
set multiplot title heading("Fig. 1: fitting y = x² from its values at ten points, SPH (Eq. 3) against CSPM (Eq. 5)", p) \
    font ",".(fontsize + 1)
set xlabel "x (dimensionless)" offset 0, 0.4
set ylabel "y (dimensionless)" offset 0.5, 0
set xrange [1:10]; set xtics 1; set ytics 20
unset key
isdata(x) = abs(x - floor(x + 0.5)) < 1e-9  # the data: the exact rows at whole x
do for [k = 1:nh] {
  h = word(hs, k)
  eval panel((k - 1) / grid_nc + 1, (k - 1) % grid_nc + 1)
  set title sprintf("h = %g Δx", real(h)) offset 0, -0.5
  plot in u 2:(strcol(1) eq h ? $3 : NaN) w l lw 2 lc rgb mcolor("exact"), \
       in u 2:(strcol(1) eq h && isdata($2) ? $3 : NaN) w p pt 6 ps 1.1 lw 1.5 lc rgb mcolor("exact"), \
       in u 2:(strcol(1) eq h ? $4 : NaN) w l lw 2 lc rgb mcolor("sph"), \
       in u 2:(strcol(1) eq h ? $5 : NaN) w l lw 2 lc rgb mcolor("cspm")
}
call "scripts/gnuplot/legend.gnuplot" 0 legend_h
unset multiplot
