# Observed convergence (examples/convergence, CSV figure,method,region,n,h_ratio,error,ratio,order):
# the error against N, log-log, one row of two panels per figure present in the CSV
# (--scene-levels 0 leaves out fig4 and fig5), one line per method, at most six a panel:
#   Fig. 2 and Fig. 3: the largest error at the two end particles | inside (the CSV's rms and 99th
#                      percentile, statistics of a jittered study, and the uncapped sbp2, a
#                      control, are left to the table)
#   Fig. 4: the bar's relative L1 error at the probe, square pulse (fig4) | smooth pulse (fig4s)
#   Fig. 5: the rod's largest error next to its ends, (a) both ends hot | (b) insulated
# A row's two panels share their methods, their colours and their error axis; its legend is at its
# right. Grey lines: orders 1 and 2 (error ~ N^-p) from each panel's largest error at its smallest
# N. Levels whose run blew up (error inf) are left out.
load "scripts/gnuplot/common.gnuplot"
figs = ""
do for [fig in "fig2 fig3 fig4 fig5"] {
  if (int(system("awk -F, 'NR > 1 && index($1, \"".fig."\") == 1' '".in."' | wc -l")) > 0) { figs = figs." ".fig }
}
nfig = words(figs)
# the page: a row of about 230 pixels per figure at the page's width
height = int(width * (0.09 + 0.3 * nfig))
eval resize
# a panel: figure f (its CSV name), region r; a series: figure:method:region
left(f) = f eq "fig4" ? "fig4" : f eq "fig5" ? "fig5a" : f
right(f) = f eq "fig4" ? "fig4s" : f eq "fig5" ? "fig5b" : f
lregion(f) = f eq "fig4" ? "probe" : f eq "fig5" ? "near_ends" : "ends"
rregion(f) = f eq "fig4" ? "probe" : f eq "fig5" ? "near_ends" : "interior"
series(f, m, r) = sprintf("< awk -F, '$1 == \"%s\" && $2 == \"%s\" && $3 == \"%s\" && $6 > 0 && $6 < 1e300' '%s'", f, m, r, in)
methods(f, r) = system(sprintf("awk -F, 'NR > 1 && $1 == \"%s\" && $3 == \"%s\" && $2 != \"sbp2_uncapped\" && !s[$2]++ {printf \"%%s \", $2}' '%s'", f, r, in))
# the largest error at the smallest N of a panel (the reference lines' anchor), and a row's error range
anchor(f, r) = system(sprintf("awk -F, '$1 == \"%s\" && $3 == \"%s\" && $2 != \"sbp2_uncapped\" && $6 > 0 && $6 < 1e300 {if (n == \"\" || $4 + 0 < n) {n = $4 + 0; e = $6} else if ($4 + 0 == n && $6 > e) e = $6} END {print n, e}' '%s'", f, r, in))
range(f) = system(sprintf("awk -F, '($1 == \"%s\" && $3 == \"%s\" || $1 == \"%s\" && $3 == \"%s\") && $2 != \"sbp2_uncapped\" && $6 > 0 && $6 < 1e300 {if (lo == \"\" || $6 < lo) lo = $6; if ($6 > hi) hi = $6; if (n0 == \"\" || $4 + 0 < n0) n0 = $4 + 0; if ($4 + 0 > n1) n1 = $4 + 0} END {print lo, hi, n0, n1}' '%s'", \
  left(f), lregion(f), right(f), rregion(f), in))
ltitle(f) = f eq "fig2" ? "Fig. 2, du/dx: at the two end particles" : f eq "fig3" ? "Fig. 3, d²u/dx²: at the two end particles" : \
            f eq "fig4" ? "Fig. 4, the bar: the square pulse" : "Fig. 5, the rod: (a) both ends hot"
rtitle(f) = f eq "fig2" ? "Fig. 2, du/dx: inside (the largest error)" : f eq "fig3" ? "Fig. 3, d²u/dx²: inside (the largest error)" : \
            f eq "fig4" ? "Fig. 4, the bar: the smooth pulse" : "Fig. 5, the rod: (b) insulated at x = L"
ylab(f) = f eq "fig4" ? "relative L1 error at mid-bar" : f eq "fig5" ? "largest |T − T_{exact}| near the ends" : "largest |estimate − exact|"
grid_nr = nfig; grid_nc = 2
grid_l = 10 * char_w; grid_r = 1 - 32 * char_w; grid_t = 1 - 4.6 * line_h; grid_b = 2.6 * line_h
grid_gx = 10 * char_w; grid_gy = 4.7 * line_h
set multiplot title heading("Convergence: the error against the number of particles N as h shrinks with Δx", \
    (params ne "" ? params."; " : "h/Δx fixed; ")."every error is dimensionless") font ",".(fontsize + 1)
set logscale xy
set format y "10^{%L}"; set format x "%g"
set xlabel "particles N" offset 0, 0.4
set key noautotitle
do for [i = 1:nfig] {
  f = word(figs, i)
  rg = range(f)
  set yrange [real(word(rg, 1)) / 3 : real(word(rg, 2)) * 3]
  set xrange [real(word(rg, 3)) / 1.25 : real(word(rg, 4)) * 1.25]
  do for [side = 1:2] {
    ff = side == 1 ? left(f) : right(f); rr = side == 1 ? lregion(f) : rregion(f)
    ms = methods(ff, rr)
    a = anchor(ff, rr); N0 = real(word(a, 1)); E0 = real(word(a, 2))
    eval panel(i, side)
    set title (side == 1 ? ltitle(f) : rtitle(f)) offset 0, -0.5
    set ylabel (side == 1 ? ylab(f) : "") offset 1, 0
    if (side == 2) {
      # the row's legend, at its right: its methods (both panels have the same) and the orders
      set key at screen grid_r + 1.5 * char_w, screen grid_t - (i - 1) * (panel_h(grid_nr) + grid_gy) \
          left top vertical reverse Left noenhanced samplen 2.5 spacing 1.05
    } else { unset key }
    plot for [k = 1:words(ms)] series(ff, word(ms, k), rr) u 4:6 w lp lw 1.5 ps 0.8 \
           pt mpoint(word(ms, k)) lc rgb mcolor(word(ms, k)) t (side == 2 ? mshort(word(ms, k)) : ""), \
         E0 * (x / N0)**-1 w l lc rgb "#777777" dt 2 lw 1.5 t (side == 2 ? "order 1" : ""), \
         E0 * (x / N0)**-2 w l lc rgb "#777777" dt 3 lw 1.5 t (side == 2 ? "order 2" : "")
  }
}
unset multiplot
