# Fig. 1: y = x^2 fitted with SPH (Eq. 3) and CSPM (Eq. 5), one panel per smoothing length.
load "scripts/gnuplot/common.gnuplot"
hs = system("tail -n +2 '".in."' | cut -d, -f1 | uniq | tr '\n' ' '")
nh = words(hs)
set multiplot layout (nh + 1) / 2, (nh > 1 ? 2 : 1) title headline("Fig. 1: y = x^2 at X = 1..10, SPH (Eq. 3) and CSPM (Eq. 5)")
set xlabel "x"
do for [k = 1:nh] {
  h = word(hs, k)
  set title "h = ".h
  plot in u 2:(strcol(1) eq h ? $3 : 1/0) w l lw 2 lc "black" t "exact", \
       in u 2:(strcol(1) eq h ? $4 : 1/0) w l lw 2 t "SPH", \
       in u 2:(strcol(1) eq h ? $5 : 1/0) w l lw 2 t "CSPM"
}
unset multiplot
