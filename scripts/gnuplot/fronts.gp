# Artificial viscosity against the Riemann flux on Fig. 4 (examples/fronts): per layout, the
# square pulse's relative L1 error at mid-bar (left) and its largest stress there (right) against
# alpha, for cspm (mirrors) and sbp with viscosity; riemann (mc limiter, characteristic variables)
# as a dashed line, with no viscosity of its own. Columns of the CSV: 1 method, 2 limiter,
# 3 variables, 4 alpha, 5 layout, 6 pulse, 7 n, 8 l1, 9 peak_GPa, 10 grew.
load "scripts/gnuplot/common.gnuplot"
layouts = system(sprintf("awk -F, 'NR > 1 && !seen[$5]++ {printf \"%%s \", $5}' '%s'", in))
n = system(sprintf("awk -F, 'NR == 2 {print $7}' '%s'", in))
nl = words(layouts)
set terminal pngcairo size 1100, 300 * nl + 60 noenhanced font ",9"
set output out
set multiplot layout nl, 2 title sprintf("Fig. 4, square pulse, n = %s: viscosity alpha against the Riemann flux (examples/fronts)", n)
rows(m, l) = sprintf("< awk -F, -v m=%s -v l=%s 'BEGIN {print \"alpha,l1,peak\"} NR > 1 && $1 == m && $5 == l && $6 == \"square\" && $10 == 0 {print $4 \",\" $8 \",\" $9}' '%s'", m, l, in)
count(m, l) = int(system(sprintf("awk -F, -v m=%s -v l=%s 'NR > 1 && $1 == m && $5 == l && $6 == \"square\" && $10 == 0 {k++} END {print k + 0}' '%s'", m, l, in)))
riemann(l, col) = real(system(sprintf("awk -F, -v l=%s 'NR > 1 && $1 == \"riemann\" && $2 == \"mc\" && $3 == \"characteristic\" && $5 == l && $6 == \"square\" {print $%d}' '%s'", l, col, in)))
set key top right
set xlabel "viscosity alpha (nu = alpha h c / 6)"
do for [l in layouts] {
  set title sprintf("%s: relative L1 error of sigma at mid-bar", l)
  set ylabel "L1"
  r = riemann(l, 8)
  c = count("cspm", l)  # 0 where every cspm run grew (off the lattice): that curve is left out
  plot (c > 0 ? rows("cspm", l) : rows("sbp", l)) u 1:(c > 0 ? $2 : NaN) w lp lw 1.5 pt 7 t (c > 0 ? "cspm (mirrors) + viscosity" : "cspm grew at every alpha"), \
       rows("sbp", l) u 1:2 w lp lw 1.5 pt 5 t "sbp + viscosity", \
       r w l dt 2 lw 2 lc rgb "black" t sprintf("riemann, mc limiter: %.3f", r)
  set title sprintf("%s: largest |sigma| at mid-bar (exact 1 GPa)", l)
  set ylabel "GPa"
  r = riemann(l, 9)
  plot (c > 0 ? rows("cspm", l) : rows("sbp", l)) u 1:(c > 0 ? $3 : NaN) w lp lw 1.5 pt 7 t (c > 0 ? "cspm (mirrors) + viscosity" : "cspm grew at every alpha"), \
       rows("sbp", l) u 1:3 w lp lw 1.5 pt 5 t "sbp + viscosity", \
       r w l dt 2 lw 2 lc rgb "black" t sprintf("riemann, mc limiter: %.4f", r), \
       1 w l lw 1 lc rgb "grey" t "exact"
}
unset multiplot
