# Fig. 4: the stress history at the probe (mid-bar by default) of the bar loaded by a pulse at its
# free end x = 0 and fixed at x = L (CSV t_us,sigma_<method>_GPa,sigma_modal_GPa,sigma_exact_GPa):
# the method's (its name from the column), the paper's modal check (the modal sum, when the run
# has one) and the exact one by the method of images, drawn last so that no dashes hide it; the
# legend below.
load "scripts/gnuplot/common.gnuplot"
m = label(colname(2))
where = strstrt(params, "probe at x = ") > 0 ? "at the probe" : "at mid-bar"
modal = int(system("awk -F, 'NR > 1 && $3 != 0 {k++} END {print k + 0}' '".in."'")) > 0  # --modes 0 writes zeros
dummy = key_add("l", mcolor("exact"), 0, 0, 2, 1, "exact (method of images)")
dummy = key_add("l", "#1f77b4", 0, 0, 1.2, 1, m)
if (modal) { dummy = key_add("l", "#ff7f0e", 0, 0, 1.5, 2, "the paper's modal check (100 modes)") }
call "scripts/gnuplot/legend.gnuplot" "rows"
grid_l = 9 * char_w; grid_r = 1 - 2 * char_w; grid_t = 1 - 3.6 * line_h; grid_b = legend_h + 2.8 * line_h
set multiplot title heading(sprintf("Fig. 4: the stress %s, %s against the exact solution", where, \
    modal ? m." and the paper's modal check" : m), params) font ",".(fontsize + 1)
eval panel(1, 1)
unset key
set xlabel "time t [µs]" offset 0, 0.4; set ylabel sprintf("stress σ %s [GPa] (compression < 0)", where)
set autoscale xfix
set offsets 0, 0, graph 0.04, graph 0.04
plot in u 1:2 w l lw 1.2 lc rgb "#1f77b4", \
     in u 1:(modal ? $3 : NaN) w l lw 1.5 dt 2 lc rgb "#ff7f0e", \
     in u 1:4 w l lw 2 lc rgb mcolor("exact")
call "scripts/gnuplot/legend.gnuplot" 0 legend_h
unset multiplot
