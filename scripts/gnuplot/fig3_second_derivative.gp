# Fig. 3: the second derivative at the particles, SPH (Eq. 11), CSPM (Eq. 12), MSPH and, with
# --virtual K, CSPM with virtual points (CSV x,exact,sph,cspm,msph[,cspm_virtual]); the black
# line is the exact derivative, the legend below. The CSV does not say which --function made it:
# the parameters' line does (the paper's u = (x - 0.5)^4 by default).
load "scripts/gnuplot/common.gnuplot"
# The paper's artifact, when it is there: CSPM (column 4) 0 at both end particles where the
# exact value (column 2) is not; the title then says so.
e_first = real(system("awk -F, 'NR == 2 {print $2}' '".in."'"))
e_last = real(system("tail -n 1 '".in."' | cut -d, -f2"))
c_first = real(system("awk -F, 'NR == 2 {print $4}' '".in."'"))
c_last = real(system("tail -n 1 '".in."' | cut -d, -f4"))
e_end = (abs(e_first) > abs(e_last) ? abs(e_first) : abs(e_last))
zero = (e_end > 0 && abs(c_first) <= 1e-9 * e_end && abs(c_last) <= 1e-9 * e_end)
p = params ne "" ? params : sprintf("%d particles", rows(in))
lab(c) = label(colname(c)).(colname(c) eq "sph" ? " (Eq. 11)" : colname(c) eq "cspm" ? " (Eq. 12)" : "")
dummy = key_add("l", mcolor("exact"), 0, 0, 2, 1, "exact")
do for [c = 3:ncols] { dummy = key_add("lp", mcolor(colname(c)), mpoint(colname(c)), 0.9, 1.5, 1, lab(c)) }
call "scripts/gnuplot/legend.gnuplot" "rows"
grid_l = 9 * char_w; grid_r = 1 - 2 * char_w; grid_t = 1 - 3.6 * line_h; grid_b = legend_h + 2.8 * line_h
set multiplot title heading(zero ? "Fig. 3: the second derivative d²u/dx² at the particles: CSPM (Eq. 12) is 0 at both ends" \
                                 : "Fig. 3: the second derivative d²u/dx² at the particles, SPH (Eq. 11), CSPM (Eq. 12) and MSPH", p) \
    font ",".(fontsize + 1)
eval panel(1, 1)
unset key
set xlabel "x (dimensionless)" offset 0, 0.4; set ylabel "d²u/dx² (dimensionless)"
set autoscale xfix; set offsets graph 0.02, graph 0.02, graph 0.04, graph 0.04
plot in u 1:2 w l lw 2 lc rgb mcolor("exact"), \
     for [c = 3:ncols] in u 1:c w lp lw 1.5 pt mpoint(colname(c)) ps 0.9 lc rgb mcolor(colname(c))
call "scripts/gnuplot/legend.gnuplot" 0 legend_h
unset multiplot
