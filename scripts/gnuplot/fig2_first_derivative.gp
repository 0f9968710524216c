# Fig. 2: the first derivative at the particles (CSV x,exact,sph,cspm,msph,sbp,sbp2[,cspm_virtual]).
# Left, the paper's picture: SPH (Eq. 6) and CSPM (Eq. 10) against the exact derivative (black
# line). Right, where the corrected estimates part: their error, estimate - exact, at each
# particle (SPH's, many times larger at the ends, only in the title). Each panel's own legend
# below it. The CSV does not say which --function made it, nor SBP2's h (its own, 2.5 dx for the
# cubic, when the run's is smaller): the parameters' line does ("h = 1.5 Δx (SBP2: 2.5 Δx)",
# scripts/headline), and SBP2's entry then names its h.
load "scripts/gnuplot/common.gnuplot"
n = rows(in)
p = params ne "" ? params : sprintf("%d particles", n)
# SPH's largest |error|, for the right panel's title
sph = 0; do for [c = 3:ncols] { if (colname(c) eq "sph") { sph = c } }
sph_err = sph ? real(system(sprintf("awk -F, 'NR > 1 {e = $%d - $2; if (e < 0) e = -e; if (e > m) m = e} END {print m + 0}' '%s'", sph, in))) : 0
# SBP2's own h, from the parameters' line ("... h = 1.5 Δx (SBP2: 2.5 Δx), ..."), for its entry
h2 = ""
do for [k = 1:words(params) - 1] { if (word(params, k) eq "(SBP2:") { h2 = word(params, k + 1) } }
name(m) = m eq "sbp2" && h2 ne "" ? sprintf("SBP2 (h = %s Δx)", h2) : m eq "sph" ? "SPH (Eq. 6)" : m eq "cspm" ? "CSPM (Eq. 10)" : label(m)
left_series(m) = (m eq "sph" || m eq "cspm")
# each panel's own legend, below it: the left panel's series (the exact line, SPH, CSPM), the
# right panel's (every estimate but SPH)
left_keys = 'K_n = 0; dummy = key_add("l", mcolor("exact"), 0, 0, 2, 1, "exact"); ' . \
  'do for [c = 3:ncols] { if (left_series(colname(c))) { dummy = key_add("lp", mcolor(colname(c)), mpoint(colname(c)), 0.9, 1.5, 1, name(colname(c))) } }'
right_keys = 'K_n = 0; do for [c = 3:ncols] { if (c != sph) { dummy = key_add("lp", mcolor(colname(c)), mpoint(colname(c)), 0.9, 1.5, 1, name(colname(c))) } }'
grid_nr = 1; grid_nc = 2
grid_l = 11 * char_w; grid_r = 1 - 2 * char_w
grid_gx = 12 * char_w
mid = grid_l + panel_w(2) + grid_gx / 2  # the two legends' border
eval left_keys; call "scripts/gnuplot/legend.gnuplot" "rows" 0 mid; lh = legend_h
eval right_keys; call "scripts/gnuplot/legend.gnuplot" "rows" mid 1; rh = legend_h; strip = rh > lh ? rh : lh
grid_t = 1 - 4.8 * line_h; grid_b = strip + 2.8 * line_h
set autoscale xfix; set offsets graph 0.02, graph 0.02, 0, 0
set multiplot title heading("Fig. 2: the first derivative du/dx at the particles, SPH (Eq. 6) and CSPM (Eq. 10) against the exact", p) \
    font ",".(fontsize + 1)
unset key
set xlabel "x (dimensionless)" offset 0, 0.4
eval panel(1, 1)
set title "du/dx: the estimates and the exact (line)" offset 0, -0.5
set ylabel "du/dx (dimensionless)" offset 0.5, 0
plot in u 1:2 w l lw 2 lc rgb mcolor("exact"), \
     for [c = 3:ncols] in u 1:(colname(c) eq "sph" || colname(c) eq "cspm" ? column(c) : NaN) \
       w lp lw 1.5 pt mpoint(colname(c)) ps 0.9 lc rgb mcolor(colname(c))
eval panel(1, 2)
set title (sph ? sprintf("the error of the corrected estimates (SPH's reaches %.3g)", sph_err) : "the error of the estimates") offset 0, -0.5
set ylabel "estimate − exact (dimensionless)" offset 0.5, 0
plot 0 w l lw 1 lc rgb "#888888", \
     for [c = 3:ncols] in u 1:(c != sph ? column(c) - $2 : NaN) w lp lw 1.5 pt mpoint(colname(c)) ps 0.9 lc rgb mcolor(colname(c))
# each panel's legend below it, their first rows level
eval left_keys; call "scripts/gnuplot/legend.gnuplot" strip - lh strip 0 mid
eval right_keys; call "scripts/gnuplot/legend.gnuplot" strip - rh strip mid 1
unset multiplot
