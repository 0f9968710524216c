# Fig. 2: the first derivative at the particles (CSV x,exact,sph,cspm,msph,sbp,sbp2[,cspm_virtual]).
# Left, the paper's picture: SPH (Eq. 6) and CSPM (Eq. 10) against the exact derivative (black
# line). Right, where the corrected estimates part: their error, estimate - exact, at each
# particle (SPH's, many times larger at the ends, only in the title). One legend below both.
# The CSV does not say which --function made it: the parameters' line does (u = 100 sin x, the
# paper's, by default).
load "scripts/gnuplot/common.gnuplot"
n = rows(in)
p = params ne "" ? params : sprintf("%d particles", n)
# SPH's largest |error|, for the right panel's title
sph = 0; do for [c = 3:ncols] { if (colname(c) eq "sph") { sph = c } }
sph_err = sph ? real(system(sprintf("awk -F, 'NR > 1 {e = $%d - $2; if (e < 0) e = -e; if (e > m) m = e} END {print m + 0}' '%s'", sph, in))) : 0
# one legend for the page, below the panels
dummy = key_add("l", mcolor("exact"), 0, 0, 2, 1, "exact")
do for [c = 3:ncols] { dummy = key_add("lp", mcolor(colname(c)), mpoint(colname(c)), 0.9, 1.5, 1, label(colname(c))) }
call "scripts/gnuplot/legend.gnuplot" "rows"
grid_nr = 1; grid_nc = 2
grid_l = 11 * char_w; grid_r = 1 - 2 * char_w; grid_t = 1 - 4.8 * line_h; grid_b = legend_h + 2.8 * line_h
grid_gx = 12 * char_w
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
# one legend for both panels: every column of the CSV
call "scripts/gnuplot/legend.gnuplot" 0 legend_h
unset multiplot
