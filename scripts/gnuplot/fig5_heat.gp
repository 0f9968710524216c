# Fig. 5: temperature profiles at the output times: (a) both ends hot, (b) insulated at x = L.
load "scripts/gnuplot/common.gnuplot"
set multiplot layout 1, 2 title headline("Fig. 5: heat conduction in a rod")."\nCSPM (points) and Fourier series (lines)"
set xlabel "x [m]"; set ylabel "T"; set yrange [0:1.05]; set key outside bottom center horizontal maxrows 2 font ",8"
do for [cs in "both-hot insulated"] {
  ts = system("awk -F, 'NR > 1 && $1 == \"".cs."\" && !seen[$2]++ {printf \"%s \", $2}' '".in."'")
  set title cs
  if (words(ts) > 0) {
    plot for [t in ts] in u 3:(strcol(1) eq cs && strcol(2) eq t ? $5 : 1/0) w l lw 1.5 lc "gray" notitle, \
         for [t in ts] in u 3:(strcol(1) eq cs && strcol(2) eq t ? $4 : 1/0) w p pt 7 ps 0.6 t sprintf("t = %g s", real(t))
  }
}
unset multiplot
