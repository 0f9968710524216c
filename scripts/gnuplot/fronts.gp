# Artificial viscosity against the Riemann flux on Fig. 4's square pulse (examples/fronts): per
# layout (a row), the relative L1 error of the stress at mid-bar (left) and its largest value
# there (right, exact 1 GPa: above it is overshoot, the ringing) against alpha, for cspm (mirrors)
# and sbp with viscosity; the Riemann flux (mc limiter, characteristic variables), which has no
# viscosity, as a dashed line, its value in the panel's title. One legend below. Columns of the
# CSV: 1 method, 2 limiter, 3 variables, 4 alpha, 5 layout, 6 pulse, 7 n, 8 l1, 9 peak_GPa, 10 grew.
load "scripts/gnuplot/common.gnuplot"
layouts = system(sprintf("awk -F, 'NR > 1 && !seen[$5]++ {printf \"%%s \", $5}' '%s'", in))
n = system(sprintf("awk -F, 'NR == 2 {print $7}' '%s'", in))
nl = words(layouts)
height = int((230 * nl + 150) * width / 1100)
eval resize
rows(m, l) = sprintf("< awk -F, -v m=%s -v l=%s 'NR > 1 && $1 == m && $5 == l && $6 == \"square\" && $10 == 0 {print $4 \",\" $8 \",\" $9}' '%s'", m, l, in)
count(m, l) = int(system(sprintf("awk -F, -v m=%s -v l=%s 'NR > 1 && $1 == m && $5 == l && $6 == \"square\" && $10 == 0 {k++} END {print k + 0}' '%s'", m, l, in)))
riemann(l, col) = real(system(sprintf("awk -F, -v l=%s 'NR > 1 && $1 == \"riemann\" && $2 == \"mc\" && $3 == \"characteristic\" && $5 == l && $6 == \"square\" {print $%d}' '%s'", l, col, in)))
lname(l) = l[1:6] eq "jitter" ? sprintf("jittered ±%s Δx", l[7:]) : l
dummy = key_add("lp", mcolor("cspm"), mpoint("cspm"), 1, 1.5, 1, "CSPM (mirror particles) + viscosity")  # "CSPM grew": at every α
dummy = key_add("lp", mcolor("sbp"), mpoint("sbp"), 1, 1.5, 1, "SBP + viscosity")
dummy = key_add("l", mcolor("riemann"), 0, 0, 2, 2, "Riemann flux, mc limiter (no viscosity; its value in the titles)")
dummy = key_add("l", "#999999", 0, 0, 1, 1, "exact peak, 1 GPa")
call "scripts/gnuplot/legend.gnuplot" "rows"
grid_nr = nl; grid_nc = 2
grid_l = 9 * char_w; grid_r = 1 - 2 * char_w; grid_t = 1 - 4.8 * line_h; grid_b = legend_h + 2.8 * line_h
grid_gx = 10 * char_w; grid_gy = 4.4 * line_h
set multiplot title heading("Fig. 4's square pulse without the ringing: artificial viscosity α against the Riemann flux", \
    params ne "" ? params : sprintf("%s particles", n)) font ",".(fontsize + 1)
set key noautotitle; unset key  # (the inputs below have no header row)
set xlabel "viscosity α (ν = α h c / 6)" offset 0, 0.4
a = system(sprintf("awk -F, 'NR > 1 && $1 != \"riemann\" {if (lo == \"\" || $4 < lo) lo = $4; if ($4 > hi) hi = $4} END {print lo + 0, hi + 0}' '%s'", in))
a0 = real(word(a, 1)); a1 = real(word(a, 2)); a1 = a1 > a0 ? a1 : a0 + 1
set xrange [a0 - 0.03 * (a1 - a0) : a1 + 0.03 * (a1 - a0)]
set offsets 0, 0, graph 0.08, graph 0.08
do for [i = 1:nl] {
  l = word(layouts, i)
  c = count("cspm", l)  # 0 where every cspm run grew (off the lattice): that series is left out
  grew = c > 0 ? "" : "; CSPM grew"
  do for [side = 1:2] {
    eval panel(i, side)
    col = side == 1 ? 2 : 3
    r = riemann(l, side == 1 ? 8 : 9)
    set title (side == 1 ? sprintf("%s: the L1 error at mid-bar; Riemann %.3f%s", lname(l), r, grew) \
                         : sprintf("%s: the largest |σ| at mid-bar; Riemann %.4f GPa%s", lname(l), r, grew)) offset 0, -0.5
    set ylabel (side == 1 ? "relative L1 error (dimensionless)" : "largest |σ| [GPa]") offset 1, 0
    cmd = "plot " . (c > 0 ? "rows('cspm', l) u 1:col w lp lw 1.5 pt mpoint('cspm') lc rgb mcolor('cspm'), " : "") . \
      "rows('sbp', l) u 1:col w lp lw 1.5 pt mpoint('sbp') lc rgb mcolor('sbp'), " . \
      "r w l dt 2 lw 2 lc rgb mcolor('riemann')" . (side == 2 ? ", 1 w l lw 1 lc rgb '#999999'" : "")
    eval cmd
  }
}
call "scripts/gnuplot/legend.gnuplot" 0 legend_h
unset multiplot
