# Fig. 5: temperature profiles along the rod at the output times (CSV case,t,x,T,T_exact): (a) T = 1
# at both ends, (b) T = 1 at x = 0, insulated at x = L; the particles' values as points, the
# Fourier series as grey lines, one colour a time; one legend below both panels. Late times whose
# profile lies on T = 1 (every particle within 0.01 of it) hide one another: when a panel has two
# or more, a line inside it names them.
load "scripts/gnuplot/common.gnuplot"
cases = system("awk -F, 'NR > 1 && !s[$1]++ {printf \"%s \", $1}' '".in."'")
ts = system("awk -F, 'NR > 1 && !s[$2]++ {printf \"%s \", $2}' '".in."'")  # every case's times, in order
nc = words(cases); nt = words(ts)
L = real(system("awk -F, 'NR > 1 && $3 > m {m = $3} END {print m + 0}' '".in."'"))  # the rod's length
casetitle(cs) = cs eq "both-hot" ? "(a) T = 1 at both ends" : (cs eq "insulated" ? "(b) T = 1 at x = 0, insulated at x = L" : cs)
# a time's colour (seven, spread over the times)
palette7 = "#1f77b4 #ff7f0e #2ca02c #d62728 #9467bd #8c564b #e377c2"
tcolor(k) = word(palette7, nt > 1 ? 1 + int(floor((k - 1) * 6.0 / (nt - 1) + 0.5)) : 1)
tname(t) = t < 1 ? sprintf("t = %g ms", t * 1e3) : sprintf("t = %g s", t)
# one legend for the page, below the panels
do for [k = 1:nt] { dummy = key_add("p", tcolor(k), 7, 0.9, 1, 1, tname(real(word(ts, k)))) }
dummy = key_add("l", "#aaaaaa", 0, 0, 1.5, 1, "Fourier series")
call "scripts/gnuplot/legend.gnuplot" "rows"
grid_nr = 1; grid_nc = nc
grid_l = 10 * char_w; grid_r = 1 - 2 * char_w; grid_t = 1 - 4.8 * line_h; grid_b = legend_h + 2.8 * line_h
grid_gx = 12 * char_w
p = params ne "" ? params : sprintf("%d particles", int(system("awk -F, -v c=".word(cases, 1)." -v t=".word(ts, 1)." 'NR > 1 && $1 == c && $2 == t {k++} END {print k + 0}' '".in."'")))
set multiplot title heading(sprintf("Fig. 5: the temperature along the rod at %d times, the particles (points) against the Fourier series (lines)", nt), p) \
    font ",".(fontsize + 1)
unset key
set xlabel "x [m]" offset 0, 0.4; set ylabel "temperature T (dimensionless)" offset 0.5, 0
set yrange [0:1.05]; set autoscale xfix; set offsets graph 0.02, graph 0.02, 0, 0
# a case's times on T = 1: every particle within 0.01 of it (in ms, in order)
flat(cs) = system(sprintf("awk -F, -v c=%s 'NR > 1 && $1 == c {d = $4 - 1; if (d < 0) d = -d; if (!($2 in m)) {m[$2] = 0; o[++n] = $2} if (d > m[$2]) m[$2] = d} END {for (k = 1; k <= n; ++k) if (m[o[k]] < 0.01) printf \"%%g \", o[k] * 1e3}' '%s'", cs, in))
# "5, 10 and 20 ms"
and_list(w) = words(w) == 1 ? word(w, 1) : words(w) == 2 ? word(w, 1)." and ".word(w, 2) : word(w, 1).", ".and_list(w[strlen(word(w, 1)) + 2:])
do for [j = 1:nc] {
  cs = word(cases, j)
  eval panel(1, j)
  set title casetitle(cs) offset 0, -0.5
  fl = flat(cs)
  unset label
  if (words(fl) >= 2) { set label 1 sprintf("t = %s ms:\nall on T = 1 (within 0.01)", and_list(fl)) at first L / 2, first 0.95 center front }
  plot for [k = 1:nt] in u 3:(strcol(1) eq cs && strcol(2) eq word(ts, k) ? $5 : NaN) w l lw 1.5 lc rgb "#aaaaaa", \
       for [k = 1:nt] in u 3:(strcol(1) eq cs && strcol(2) eq word(ts, k) ? $4 : NaN) w p pt 7 ps 0.6 lc rgb tcolor(k)
}
call "scripts/gnuplot/legend.gnuplot" 0 legend_h
unset multiplot
