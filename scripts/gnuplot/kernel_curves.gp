# The kernels themselves (kernels --curves, CSV kernel,s,w,dw_ds,d2w_ds2): w, dw/ds and d2w/ds2
# against s = |x_I - x_J|/h in 1D at h = 1, one line per kernel of sph::kernels(): Eq. 4's cubic
# spline (support 2h), the quintic spline (3h), Wendland C2 (2h), each kernel's support read from
# the CSV (the largest s where w > 0); one legend below the three panels. Each kernel's curves go
# on as 0 beyond its support, out to the largest support, so that a corner there shows. The
# cubic's w'' has corners at its knots s = 1 and 2 and, w being even in x_I - x_J (s = 0 the
# point of symmetry: w''(-s) = w''(s)), at s = 0, where its slope (3) is not 0; Wendland C2's at
# s = 0 and 2; the quintic's none; Eq. 11 and the sums' quadrature lose accuracy there
# (docs/kernels.md).
load "scripts/gnuplot/common.gnuplot"
ks = system("tail -n +2 '".in."' | cut -d, -f1 | uniq | tr '\n' ' '")
nk = words(ks)
kname(k) = k eq "cubic" ? "cubic spline (Eq. 4)" : k eq "quintic" ? "quintic spline" : k eq "wendland_c2" ? "Wendland C2" : k
support(k) = real(system(sprintf("awk -F, -v k=%s 'NR > 1 && $1 == k && $3 > 0 && $2 > m {m = $2} END {print m + 0}' '%s'", k, in)))
kcolors = "#1f77b4 #d62728 #2ca02c #ff7f0e #9467bd #8c564b #17becf #e377c2 #7f7f7f"
kc(i) = word(kcolors, (i - 1) % words(kcolors) + 1)
kdash(i) = word("1 2 4", (i - 1) % 3 + 1) + 0  # solid, dashed, dash-dot: the curves stay apart where they cross
do for [i = 1:nk] {
  s = support(word(ks, i))
  dummy = key_add("l", kc(i), 0, 0, 2, kdash(i), sprintf("%s, support %.3gh", kname(word(ks, i)), ceil(s * 10 - 0.5) / 10.0))
}
# each kernel's zero beyond its support, from its last s (w = 0 there) out to the largest (a
# block a kernel: a header, for columnhead, and two points)
last_s(k) = real(system(sprintf("awk -F, -v k=%s 'NR > 1 && $1 == k && $2 > m {m = $2} END {print m + 0}' '%s'", k, in)))
smax = 0
do for [i = 1:nk] { s = last_s(word(ks, i)); smax = s > smax ? s : smax }
set print $Z
do for [i = 1:nk] { print sprintf("s,zero\n%.17g,0\n%.17g,0", last_s(word(ks, i)), smax); print ""; print "" }
unset print
call "scripts/gnuplot/legend.gnuplot" "rows"
grid_nr = 1; grid_nc = 3
grid_l = 9 * char_w; grid_r = 1 - 2 * char_w; grid_t = 1 - 5 * line_h; grid_b = legend_h + 2.8 * line_h
grid_gx = 10 * char_w
set multiplot title heading("The kernels: the weight w, its slope dw/ds and its curvature d²w/ds² against the distance s", \
    params ne "" ? params : "in 1D at h = 1, against s = |x_I − x_J| / h, the distance in smoothing lengths; " . \
    "s = 0 the point of symmetry, 0 beyond the support") font ",".(fontsize + 1)
unset key
set xlabel "s = |x_I − x_J| / h (dimensionless)" offset 0, 0.4
set autoscale xfix
do for [col = 3:5] {
  eval panel(1, col - 2)
  set title (col == 3 ? "the weight w(s)" : col == 4 ? "its slope dw/ds" : "its curvature d²w/ds²") offset 0, -0.5
  set ylabel (col == 3 ? "w [1/h]" : col == 4 ? "dw/ds [1/h]" : "d²w/ds² [1/h]") offset 0.8, 0
  plot for [i = 1:nk] in u 2:(strcol(1) eq word(ks, i) ? column(col) : NaN) w l lw 2 dt kdash(i) lc rgb kc(i), \
       for [i = 1:nk] $Z index (i - 1) u 1:2 w l lw 2 dt kdash(i) lc rgb kc(i)
}
call "scripts/gnuplot/legend.gnuplot" 0 legend_h
unset multiplot
