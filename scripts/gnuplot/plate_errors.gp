# The plate's corners (examples/plate_derivatives --csv errors, CSV method,n,N,where,error): the
# largest |estimate − exact| at the corners, on the edges, near them (within a support) and
# inside, against the number of particles N, log-log, one panel per method. Grey guides: order 1
# (error ∝ Δx ∝ 1/√N, dashed, through 3 times the first corner error) and order 2 (∝ Δx² ∝ 1/N,
# dotted, through two thirds of the first inside error). An error of zero (exact: --function linear) is not
# drawn. One legend below the panels; the run's parameters in the title's second line.
load "scripts/gnuplot/common.gnuplot"
methods = system("awk -F, 'NR > 1 && !s[$1]++ {printf \"%s \", $1}' '".in."'")
nm = words(methods)
if (nm == 0) { print "plate_errors: no rows in ".in; exit status 1 }
kinds = "corner edge near inside"
kcolor(k) = word("#d62728 #ff7f0e #2ca02c #1f77b4", k)
kpoint(k) = word("7 5 9 13", k) + 0
kname(k) = k == 1 ? "at the 4 corners" : k == 2 ? "on an edge" : k == 3 ? "near an edge (within a support)" : "inside (the rest)"
mtitle(m) = m eq "sph" ? (nm == 2 ? "SPH (Eq. 6)" : "SPH (Eq. 11)") : m eq "cspm" ? "CSPM (Eq. 10 in 2D)" : m eq "corrected" ? "the corrected Laplacian (MSPH)" : \
  m eq "least_norm" ? "its least-norm form (GMLS)" : m eq "pair" ? "the pair Laplacian (Brookshaw)" : m
# the figure, from the methods (the gradient has two, the Laplacian four)
what = nm == 2 ? "Fig. 2 on the square, the gradient of 100 sin x sin y" : "Fig. 3 on the square, the Laplacian of (x − ½)⁴ + (y − ½)⁴"
# a panel's anchors: the first size's N, its corner and inside errors
first(m, w) = real(system(sprintf("awk -F, -v m=%s -v w=%s 'NR > 1 && $1 == m && $4 == w {print $5; exit}' '%s'", m, w, in)))
N0 = real(system("awk -F, 'NR == 2 {print $3}' '".in."'"))
N1 = real(system("awk -F, 'NR > 1 && $3 > m {m = $3} END {print m}' '".in."'"))
lo = real(system("awk -F, 'NR > 1 && $5 > 0 && (m == 0 || $5 < m) {m = $5} END {print m}' '".in."'"))
hi = real(system("awk -F, 'NR > 1 && $5 > m {m = $5} END {print m}' '".in."'"))
# one method's rows of one kind (the header kept: the plot reads it), the zeros left out (a line
# joins consecutive rows only)
series(m, w) = sprintf("< awk -F, -v m=%s -v w=%s 'NR == 1 || ($1 == m && $4 == w && $5 > 0)' '%s'", m, w, in)
do for [k = 1:4] { dummy = key_add("lp", kcolor(k), kpoint(k), 1, 1.5, 1, kname(k)) }
dummy = key_add("l", "#777777", 0, 0, 1.5, 2, "order 1: error ∝ Δx ∝ 1/√N")
dummy = key_add("l", "#777777", 0, 0, 1.5, 3, "order 2: error ∝ Δx² ∝ 1/N")
call "scripts/gnuplot/legend.gnuplot" "rows"
grid_nr = 1; grid_nc = nm
grid_l = 10 * char_w; grid_r = 1 - 2.5 * char_w; grid_t = 1 - 5 * line_h; grid_b = legend_h + 2.8 * line_h
grid_gx = 9 * char_w
set multiplot title heading("The plate's corners: the largest error by kind of particle against the number of particles N", \
    what.(params ne "" ? "; ".params : "")) font ",".(fontsize + 1)
unset key
set logscale xy; set format y "10^{%L}"; set format x "10^{%L}"
set xrange [N0 / 1.5 : N1 * 1.5]; set yrange [lo / 3 : hi * 3]
set xlabel "particles N (n² on the lattice)" offset 0, 0.4
do for [j = 1:nm] {
  m = word(methods, j)
  eval panel(1, j)
  set title mtitle(m) offset 0, -0.5
  set ylabel (j == 1 ? "largest |estimate − exact| (the field's units)" : "") offset 1, 0
  c0 = first(m, "corner"); i0 = first(m, "inside")
  c0 = c0 > 0 ? 3 * c0 : hi; i0 = i0 > 0 ? i0 / 1.5 : lo
  plot c0 * sqrt(N0 / x) w l lw 1.5 dt 2 lc rgb "#777777", i0 * (N0 / x) w l lw 1.5 dt 3 lc rgb "#777777", \
       for [k = 1:4] series(m, word(kinds, k)) u 3:5 w lp lw 1.5 pt kpoint(k) ps 1 lc rgb kcolor(k)
}
call "scripts/gnuplot/legend.gnuplot" 0 legend_h
unset multiplot
