# The plate warming up (examples/plate_heat, CSV case,t,x,y,T,T_exact): colour maps over the
# square of the temperature T (top row) and of its error T − T_exact (bottom row) at up to four of
# the output times (the first, the last and, between them, evenly spread ones), for the CSV's
# first case ((a) T = 1 on all four edges, or (b) dT/dx = 0 on x = L). The error's colours are
# scaled by each time's largest |error| (written in the panel's title), so that where it sits
# shows at every time though it shrinks a thousandfold as the plate warms. The lattice is drawn
# as an image, one pixel a particle; another layout as a square point per particle.
load "scripts/gnuplot/common.gnuplot"
c1 = system("awk -F, 'NR == 2 {printf \"%s\", $1}' '".in."'")
ts = system(sprintf("awk -F, -v c=%s 'NR > 1 && $1 == c && !s[$2]++ {printf \"%%s \", $2}' '%s'", c1, in))
nt = words(ts)
if (nt == 0) { print "plate_heat: no rows in ".in; exit status 1 }
ncol = nt < 4 ? nt : 4
pick(j) = ncol == 1 ? 1 : 1 + int(floor((j - 1) * (nt - 1.0) / (ncol - 1) + 0.5))  # the times shown
# one frame: the rows of case c1 at time t (the header kept: the plot reads it)
frame(t) = sprintf("< awk -F, -v c=%s -v t=%s 'NR == 1 || ($1 == c && $2 == t)' '%s'", c1, t, in)
err(t) = real(system(sprintf("awk -F, -v c=%s -v t=%s 'NR > 1 && $1 == c && $2 == t {d = $5 - $6; if (d < 0) d = -d; if (d > m) m = d} END {print m + 0}' '%s'", c1, t, in)))
L = real(system("awk -F, 'NR > 1 && $3 > m {m = $3} END {print m + 0}' '".in."'"))
N = int(system(sprintf("awk -F, -v c=%s -v t=%s 'NR > 1 && $1 == c && $2 == t {k++} END {print k + 0}' '%s'", c1, word(ts, 1), in)))
nx = int(system(sprintf("awk -F, -v c=%s -v t=%s 'NR > 1 && $1 == c && $2 == t && !s[$3]++ {k++} END {print k + 0}' '%s'", c1, word(ts, 1), in)))
lattice = nx * nx == N   # every particle on a row and a column: an image
casetitle(cs) = cs eq "all-hot" ? "(a) T = 1 on all four edges" : cs eq "insulated" ? "(b) T = 1 on three edges, insulated at x = L" : cs
tname(t) = sprintf("t = %g ms", 1e3 * t)
height = int(width * 0.62); eval resize
grid_nr = 2; grid_nc = ncol
grid_l = 9 * char_w; grid_r = 1 - 16 * char_w; grid_t = 1 - 5.5 * line_h; grid_b = 3 * line_h
grid_gx = 3 * char_w; grid_gy = 4.5 * line_h
set multiplot title heading(sprintf("The plate warming up, %s: T (top) and its error T − T_{exact} (bottom)", casetitle(c1)), \
    params ne "" ? params : sprintf("%d particles", N)) font ",".(fontsize + 1)
unset key; unset grid
set size ratio -1
# (a point on an edge drawn whole: gnuplot 5.4 draws the squares of points just outside the range
# in the wrong colour)
m = lattice ? 0 : 0.5 * L / sqrt(N)
set xrange [-m : L + m]; set yrange [-m : L + m]
set xtics L / 2 format "%g"; set ytics L / 2 format "%g"
ps = (panel_w(ncol) * width) / (sqrt(N) * 11.0)   # a point's size: about its spacing (pt 5 at ps 1: about 11 pixels)
do for [r = 1:2] {
  if (r == 1) {
    set palette defined (0 "#2c3e9e", 0.35 "#4fa3c7", 0.6 "#f7f3b0", 0.8 "#f39c4a", 1 "#a50f15")
    set cbrange [0 : 1]; set cblabel "temperature T (dimensionless)"; set format cb "%g"
  } else {
    set palette defined (-1 "#2166ac", -0.5 "#92c5de", 0 "#f7f7f7", 0.5 "#f4a582", 1 "#b2182b")
    set cbrange [-1 : 1]; set cblabel "error / largest |error| at that time"
  }
  do for [j = 1:ncol] {
    t = word(ts, pick(j)); e = err(t); e = e > 0 ? e : 1
    eval panel(r, j)
    set xlabel (r == 2 ? "x [m]" : "") offset 0, 0.5
    set ylabel (j == 1 ? "y [m]" : "") offset 0, 0
    set title (r == 1 ? tname(t) : sprintf("%s: largest |error| %.2g", tname(t), e)) offset 0, -0.6
    if (j == ncol) {
      set colorbox user origin screen grid_r + 2 * char_w, screen grid_t - r * panel_h(2) - (r - 1) * grid_gy size screen 2 * char_w, screen panel_h(2)
    } else { unset colorbox }
    if (lattice) {
      plot frame(t) u 3:4:(r == 1 ? $5 : ($5 - $6) / e) w image
    } else {
      plot frame(t) u 3:4:(r == 1 ? $5 : ($5 - $6) / e) w p pt 5 ps ps lc palette
    }
  }
}
unset multiplot
