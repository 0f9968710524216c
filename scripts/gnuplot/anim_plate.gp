# Animation of the plate warming up, one frame per output time of examples/plate_heat (CSV
# case,t,x,y,T,T_exact; scripts/plots asks for 40 times, log-spaced from 1e-5 to 0.01 s), the CSV's
# first case: left, the temperature T over the square; right, its error T − T_exact, scaled by the
# frame's largest |error| (in the panel's title), so that where it sits shows as it shrinks. The
# lattice as an image, one pixel a particle; another layout as a square point per particle. Both
# panels share one palette (gnuplot's gif terminal keeps one a frame): the error's zero is its middle.
# Out: an animated GIF (gnuplot's gif terminal), into plots/ only (a few MB: not for docs/).
load "scripts/gnuplot/common.gnuplot"
c1 = system("awk -F, 'NR == 2 {printf \"%s\", $1}' '".in."'")
ts = system(sprintf("awk -F, -v c=%s 'NR > 1 && $1 == c && !s[$2]++ {printf \"%%s \", $2}' '%s'", c1, in))
nt = words(ts)
if (nt == 0) { print "anim_plate: no rows in ".in; exit status 1 }
frame(t) = sprintf("< awk -F, -v c=%s -v t=%s 'NR == 1 || ($1 == c && $2 == t)' '%s'", c1, t, in)
err(t) = real(system(sprintf("awk -F, -v c=%s -v t=%s 'NR > 1 && $1 == c && $2 == t {d = $5 - $6; if (d < 0) d = -d; if (d > m) m = d} END {print m + 0}' '%s'", c1, t, in)))
L = real(system("awk -F, 'NR > 1 && $3 > m {m = $3} END {print m + 0}' '".in."'"))
N = int(system(sprintf("awk -F, -v c=%s -v t=%s 'NR > 1 && $1 == c && $2 == t {k++} END {print k + 0}' '%s'", c1, word(ts, 1), in)))
nx = int(system(sprintf("awk -F, -v c=%s -v t=%s 'NR > 1 && $1 == c && $2 == t && !s[$3]++ {k++} END {print k + 0}' '%s'", c1, word(ts, 1), in)))
lattice = nx * nx == N
casetitle(cs) = cs eq "all-hot" ? "(a) T = 1 on all four edges" : cs eq "insulated" ? "(b) T = 1 on three edges, insulated at x = L" : cs
delay = int(800 / nt); delay = delay < 6 ? 6 : (delay > 60 ? 60 : delay)  # about 8 s a loop
width = 1000; height = 500; fontsize = 11
set terminal gif animate delay delay loop 0 size width, height enhanced font "DejaVuSans,11"
set output out
line_h = 1.6 * fontsize / height; char_w = 0.7 * fontsize / width
grid_nr = 1; grid_nc = 2
grid_l = 8 * char_w; grid_r = 1 - 12 * char_w; grid_t = 1 - 5 * line_h; grid_b = 3 * line_h; grid_gx = 18 * char_w
unset key; unset grid
set size ratio -1
m = lattice ? 0 : 0.5 * L / sqrt(N)   # (a point on an edge drawn whole, as plate_heat.gp)
set xrange [-m : L + m]; set yrange [-m : L + m]
set xtics L / 2 format "%g"; set ytics L / 2 format "%g"
set xlabel "x [m]" offset 0, 0.5; set ylabel "y [m]" offset 1, 0
ps = (panel_w(2) * width) / (sqrt(N) * 11.0)
do for [k = 1:nt] {
  t = word(ts, k); e = err(t); e = e > 0 ? e : 1
  set multiplot title heading(sprintf("The plate warming up, %s: t = %.3g ms   (frame %d of %d)", casetitle(c1), 1e3 * real(t), k, nt), \
      params ne "" ? params : sprintf("%d particles", N)) font ",12"
  do for [r = 1:2] {
    eval panel(1, r)
    set ylabel (r == 1 ? "y [m]" : "")
    if (r == 1) {  # (one palette for both: a GIF frame keeps one, the last set)
      set palette defined (0 "#2c3e9e", 0.35 "#4fa3c7", 0.6 "#f7f3b0", 0.8 "#f39c4a", 1 "#a50f15")
      set cbrange [0 : 1]; set cblabel "temperature T"; set title "the temperature T (dimensionless)" offset 0, -0.6
    } else {
      set cbrange [-1 : 1]; set cblabel "error / largest |error|"
      set title sprintf("its error T − T_{exact}: largest |error| %.2g", e) offset 0, -0.6
    }
    if (lattice) { plot frame(t) u 3:4:(r == 1 ? $5 : ($5 - $6) / e) w image }
    else { plot frame(t) u 3:4:(r == 1 ? $5 : ($5 - $6) / e) w p pt 5 ps ps lc palette }
  }
  unset multiplot
}
unset output
