# Work-precision diagram of examples/tradeoff: error against wall time, log-log, a point per run
# (every n, h/dx, integrator and end treatment of a method alike), and the best front drawn: the
# smallest error any run of the scene reached within a given time (a staircase through the runs
# that no other run beats on both). A row per layout; three columns: the bar's centred operators
# (cspm, fd, sbp, sbp2, and literal: cspm's own numbers by O(N^2) sums), the bar's remedies for the
# ringing fronts (the Riemann flux, artificial viscosity: the methods "m+vA"), and the rod. Each
# panel draws its own runs' front; the two bar panels share the axes, and each shows the other's
# runs as small grey dots. Runs that blew up (error = inf) have no error to draw: they are left
# out, and the panel's title counts them by method. A colour and a point type per method, the
# same in every panel; the title's last line says what parts the points of one colour (n, h/dx,
# the rod's integrator: read from the CSV); one legend below.
# Columns of the CSV: 1 scene, 2 layout, 3 method, 4 boundary, 5 integrator, 6 n, 7 h_ratio,
# 10 wall_s, 12 error, 13 blew_up, 15 t_end.
load "scripts/gnuplot/common.gnuplot"
words_of(col, cond) = system(sprintf("awk -F, 'NR > 1 && (%s) && !seen[$%d]++ {printf \"%%s \", $%d}' '%s'", cond, col, col, in))
scenes = words_of(1, "1")
layouts = words_of(2, "1")
remedy(m) = (m eq "riemann" || strstrt(m, "+v") > 0)
# the panels: bar operators, bar remedies (when the bar has any), rod
bar_ops = words_of(3, "$1 == \"bar\" && $3 != \"riemann\" && $3 !~ /[+]v/")
bar_rem = words_of(3, "$1 == \"bar\" && ($3 == \"riemann\" || $3 ~ /[+]v/)")
rod_ms = words_of(3, "$1 == \"rod\"")
cols = (words(bar_ops) > 0 ? "bar_ops " : "").(words(bar_rem) > 0 ? "bar_rem " : "").(words(rod_ms) > 0 ? "rod" : "")
nl = words(layouts); ncol = words(cols)
width = int(width * (0.45 * ncol + 0.1)); height = int((250 * nl + 160) * width / 1400)
eval resize
# a method: its colour and point (cspm+vA and sbp+vA: their method's colour, open points)
base(m) = strstrt(m, "+v") > 0 ? m[1:strstrt(m, "+v") - 1] : m
tcolor(m) = mcolor(base(m))
tpoint(m) = strstrt(m, "+v") > 0 ? (base(m) eq "sbp" ? 12 : 6) : mpoint(m)
tname(m) = strstrt(m, "+v") > 0 ? sprintf("%s + viscosity α = %s", mshort(base(m)), m[strstrt(m, "+v") + 2:]) : \
  m eq "literal" ? "literal sums (CSPM's numbers, O(N²))" : m eq "fd" ? "FD, three-point differences" : mshort(m)
cmethods(c) = c eq "bar_ops" ? bar_ops : c eq "bar_rem" ? bar_rem : rod_ms
cscene(c) = c eq "rod" ? "rod" : "bar"
inpanel(c) = c eq "bar_ops" ? "$3 != \"riemann\" && $3 !~ /[+]v/" : c eq "bar_rem" ? "($3 == \"riemann\" || $3 ~ /[+]v/)" : "1"
other(c) = c eq "bar_ops" ? "bar_rem" : c eq "bar_rem" ? "bar_ops" : ""
rows(s, l, m) = sprintf("< awk -F, -v s=%s -v l=%s -v m='%s' 'NR > 1 && $1 == s && $2 == l && $3 == m && $13 == 0 && $12 < 1e300 {print $10 \",\" $12}' '%s'", s, l, m, in)
others(s, l, c) = sprintf("< awk -F, -v s=%s -v l=%s 'NR > 1 && $1 == s && $2 == l && $13 == 0 && $12 < 1e300 && !(%s) {print $10 \",\" $12}' '%s'", s, l, inpanel(c), in)
# a panel's front: its runs sorted by time, each kept when its error is below every faster run's
front(s, l, c) = sprintf("< awk -F, -v s=%s -v l=%s 'NR > 1 && $1 == s && $2 == l && $13 == 0 && $12 < 1e300 && (%s) {print $10, $12}' '%s' | sort -g | awk 'NR == 1 || $2 < m {m = $2; print $1 \",\" $2}'", s, l, inpanel(c), in)
# a panel's runs that blew up, by method: "2 cspm 2 literal"
grew(s, l, c) = system(sprintf("awk -F, -v s=%s -v l=%s 'NR > 1 && $1 == s && $2 == l && $13 == 1 && (%s) {if (!k[$3]++) o[++n] = $3} END {for (i = 1; i <= n; ++i) printf \"%%d %%s \", k[o[i]], o[i]}' '%s'", s, l, inpanel(c), in))
# "4 CSPM, 2 literal sums (…)"
grew_words(g) = words(g) == 0 ? "" : sprintf("%s %s", word(g, 1), tname(word(g, 2))).(words(g) > 2 ? ", ".grew_words(g[strlen(word(g, 1)) + strlen(word(g, 2)) + 3:]) : "")
# a scene and layout's ranges (the bar's two panels alike), of the runs with an error
range(s, l) = system(sprintf("awk -F, -v s=%s -v l=%s 'NR > 1 && $1 == s && $2 == l && $13 == 0 && $12 < 1e300 {if (t0 == \"\" || $10 < t0) t0 = $10; if ($10 > t1) t1 = $10; if (e0 == \"\" || $12 < e0) e0 = $12; if ($12 > e1) e1 = $12} END {print t0, t1, e0, e1}' '%s'", s, l, in))
lname(l) = l[1:6] eq "jitter" ? sprintf("jittered by up to ±%s Δx", l[7:]) : l
t_end(s) = real(system(sprintf("awk -F, -v s=%s 'NR > 1 && $1 == s {print $15; exit}' '%s'", s, in)))
ctitle(c, l) = c eq "bar_ops" ? sprintf("bar, %s: the centred operators", lname(l)) : \
               c eq "bar_rem" ? sprintf("bar, %s: remedies for the fronts", lname(l)) : sprintf("rod, %s", lname(l))
ylab(c) = c eq "rod" ? sprintf("largest |T − T_{exact}| at t = %g ms", t_end("rod") * 1e3) : sprintf("relative L1 error of σ at mid-bar, 0–%g µs", t_end("bar") * 1e6)
# the legend: every method once, then the front, the other panel's runs, the runs that blew up
listed = " "
do for [c in cols] {
  ms = cmethods(c)
  do for [k = 1:words(ms)] {
    m = word(ms, k)
    if (strstrt(listed, " ".m." ") == 0) { listed = listed.m." "; dummy = key_add("p", tcolor(m), tpoint(m), 1.1, 1.5, 1, tname(m)) }
  }
}
dummy = key_add("l", "#000000", 0, 0, 1.5, 1, "the panel's best front (the least error its runs reached in that time)")
if (words(bar_ops) > 0 && words(bar_rem) > 0) { dummy = key_add("p", "#aaaaaa", 7, 0.6, 1, 1, "the bar's other panel's runs") }
call "scripts/gnuplot/legend.gnuplot" "rows"
# what parts the points of one colour: the CSV's n of each scene, its h/dx (sbp2's own apart; fd
# and riemann have none) and the integrators of a scene that ran more than one
vals(cond, col) = system(sprintf("awk -F, 'NR > 1 && (%s) && $%d != \"nan\" && !k[$%d]++ {o[++n] = $%d} END {for (i = 1; i <= n; ++i) printf \"%%s%%s\", (i > 1 ? \", \" : \"\"), o[i]}' '%s'", cond, col, col, col, in))
inames(l) = system(sprintf("printf '%%s' '%s' | sed 's/euler/forward Euler/; s/heun/Heun/; s/symplectic/symplectic Euler/'", l))
sep = ""
do for [sc in scenes] { sep = sep.(sep eq "" ? "" : "; ").sprintf("%s %s", sc, vals(sprintf("$1 == \"%s\"", sc), 6)) }
sep = "one colour, one method: its points differ in n (".sep.")"
hs = vals("$3 != \"sbp2\"", 7); h2 = vals("$3 == \"sbp2\"", 7)
sep = sep.(hs ne "" ? ", h/Δx (".hs.(h2 ne "" && h2 ne hs ? "; SBP2 ".h2 : "").(strstrt(" ".bar_ops.bar_rem.rod_ms." ", " fd ") + strstrt(" ".bar_rem." ", " riemann ") > 0 ? "; none for FD and the Riemann flux" : "").")" : "")
do for [sc in scenes] {
  ig = vals(sprintf("$1 == \"%s\" && $3 != \"riemann\"", sc), 5)
  if (strstrt(ig, ",") > 0) { sep = sep.sprintf(" and, on the %s, the integrator (%s)", sc, inames(ig)) }
}
# a panel's title: two lines when any panel has runs that grew
anygrew = int(system(sprintf("awk -F, 'NR > 1 && $13 == 1 {k++} END {print k + 0}' '%s'", in))) > 0
grid_nr = nl; grid_nc = ncol
grid_l = 8 * char_w; grid_r = 1 - 2 * char_w; grid_t = 1 - (5.8 + anygrew) * line_h; grid_b = legend_h + 2.8 * line_h
grid_gx = 10 * char_w; grid_gy = (4.4 + anygrew) * line_h
set multiplot title heading("Work against precision: the error of each run against its wall time, and the best front", \
    (params ne "" ? params : "a point a run; the times of one machine"))."\n{/*0.82 ".sep."}" font ",".(fontsize + 1)
set logscale xy
set format x "10^{%L}"; set format y "10^{%L}"
set xlabel "wall time per run [s]" offset 0, 0.4
set key noautotitle; unset key  # (the inputs below have no header row)
do for [j = 1:ncol] {
  c = word(cols, j); s = cscene(c)
  do for [i = 1:nl] {
    l = word(layouts, i)
    rg = range(s, l)
    t0 = real(word(rg, 1)); t1 = real(word(rg, 2)); e0 = real(word(rg, 3)); e1 = real(word(rg, 4))
    set xrange [t0 / 1.6 : t1 * 1.6]
    set yrange [e0 / 1.6 : e1 * 2.5]
    eval panel(i, j)
    g = grew(s, l, c)
    gn = 0; do for [k = 1:words(g):2] { gn = gn + int(word(g, k)) }
    set title ctitle(c, l).(gn > 0 ? sprintf("\n{/*0.85 %d run%s grew (no error, not drawn): %s}", gn, gn > 1 ? "s" : "", grew_words(g)) : "") offset 0, -0.5
    set ylabel ylab(c) offset 1, 0
    # the panel's methods with a run that did not blow up (a series with no point is left out)
    ms = system(sprintf("awk -F, -v s=%s -v l=%s 'NR > 1 && $1 == s && $2 == l && $13 == 0 && $12 < 1e300 && (%s) && !seen[$3]++ {printf \"%%s \", $3}' '%s'", s, l, inpanel(c), in))
    no = other(c) ne "" ? int(system(sprintf("awk -F, -v s=%s -v l=%s 'NR > 1 && $1 == s && $2 == l && $13 == 0 && $12 < 1e300 && !(%s) {k++} END {print k + 0}' '%s'", s, l, inpanel(c), in))) : 0
    # the front first, the other panel's runs over it (its corners are runs), this panel's on top
    cmd = "plot front(s, l, c) u 1:2 w steps lw 1.5 lc rgb '#000000'" . \
      (no > 0 ? ", others(s, l, c) u 1:2 w p pt 7 ps 0.6 lc rgb '#aaaaaa'" : "") . \
      (words(ms) > 0 ? ", for [k = 1:words(ms)] rows(s, l, word(ms, k)) u 1:2 w p pt tpoint(word(ms, k)) ps 1.1 lw 1.5 lc rgb tcolor(word(ms, k))" : "")
    eval cmd
  }
}
call "scripts/gnuplot/legend.gnuplot" 0 legend_h
unset multiplot
