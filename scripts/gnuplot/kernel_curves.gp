# The kernels themselves (kernels --curves): w, dw/ds and d2w/ds2 against s = |x_I - x_J|/h in
# 1D at h = 1, one line per kernel of sph::kernels(): Eq. 4's cubic spline (support 2h), the
# quintic spline (3h), Wendland C2 (2h). The cubic's w'' has corners at s = 0 and at its knots
# s = 1, 2, and Wendland C2's at s = 0, where Eq. 11 and the sums' quadrature lose accuracy (docs/kernels.md).
load "scripts/gnuplot/common.gnuplot"
ks = system("tail -n +2 '".in."' | cut -d, -f1 | uniq | tr '\n' ' '")
set multiplot layout 1, 3 title headline("The kernels in 1D at h = 1 (sph::kernels())")
set xlabel "s = |x_I - x_J| / h"
set key top right
do for [col = 3:5] {
  set title (col == 3 ? "w(s)" : col == 4 ? "dw/ds" : "d2w/ds2")
  plot for [k in ks] in u 2:(strcol(1) eq k ? column(col) : 1/0) w l lw 2 t k
}
unset multiplot
