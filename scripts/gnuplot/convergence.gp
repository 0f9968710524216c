# Observed convergence: error against N (log-log), one panel per figure present in the CSV
# (--scene-levels 0 leaves out fig4 and fig5), one line per method and region: Figs. 2 and 3 at
# the ends and inside (the largest error; the CSV's rms and 99th percentile, statistics of a
# jittered study, and the uncapped sbp2, a control, are left to the table), the bar at its probe
# (relative L1), the rod next to its ends. Levels whose run blew up (error inf) are left out.
load "scripts/gnuplot/common.gnuplot"
# wider than the default: the keys outside each panel take almost half of its width
set terminal pngcairo size int(width * 1.364), int(height * 1.184) noenhanced font ",".fontsize
set output out
set key noautotitle
# more series than the 8 colours: series 9 to 16 repeat them, dashed and with open points
do for [k = 9:16] { set linetype k dashtype 2 pointtype 6 }
set linetype cycle 16
series(k) = sprintf("< awk -F, '$1\":\"$2\":\"$3 == \"%s\" && $6 > 0 && $6 < 1e300' '%s'", k, in)
figs = ""
do for [fig in "fig2 fig3 fig4 fig5"] {
  if (int(system("awk -F, 'NR > 1 && index($1, \"".fig."\") == 1' '".in."' | wc -l")) > 0) { figs = figs." ".fig }
}
nfig = words(figs)
set multiplot layout (nfig > 2 ? 2 : 1), (nfig > 1 ? 2 : 1) \
    title "Convergence under refinement (h = h_ratio * dx shrinks with dx)".(summary eq "" ? "" : "\n".summary)
# a series "figure:method:region" and its legend, e.g. "fig4s:sbp:probe" -> "SBP (summation by parts), smooth pulse"
head(k) = k[1:strstrt(k, ":") - 1]
tail(k) = k[strstrt(k, ":") + 1:strlen(k)]
case(f) = f eq "fig4" ? ", square pulse" : f eq "fig4s" ? ", smooth pulse" : f eq "fig5a" ? ", (a) both hot" : \
  f eq "fig5b" ? ", (b) insulated" : ""
where(r) = r eq "interior" ? ", inside" : r eq "ends" ? ", ends" : ""
legend(k) = method(head(tail(k))).where(tail(tail(k))).case(head(k))
wanted = "$3 == \"ends\" && $1 !~ /^fig5/ || $3 == \"interior\" && $1 !~ /^fig[45]/ || $3 == \"probe\" || $3 == \"near_ends\" && $1 ~ /^fig5/"
set logscale xy; set format y "%.0e"; set xlabel "N"
set key outside right font ",8"
do for [fig in figs] {
  keys = system("awk -F, 'NR > 1 && index($1, \"".fig."\") == 1 && $2 != \"sbp2_uncapped\" && (".wanted.") && !s[$1\":\"$2\":\"$3]++ {printf \"%s:%s:%s \", $1, $2, $3}' '".in."'")
  set title (fig eq "fig2" ? "Fig. 2: du/dx, largest error at the ends and inside" : \
             fig eq "fig3" ? "Fig. 3: d2u/dx2, largest error at the ends and inside" : \
             fig eq "fig4" ? "Fig. 4: the bar, relative L1 at the probe" : "Fig. 5: the rod, largest error next to the ends")
  set ylabel (fig eq "fig4" ? "relative L1 of the history" : "max |error|")
  # reference slopes, orders 1 and 2 (error ~ N^-p), from the panel's largest error at its smallest N
  anchor = system("awk -F, 'NR > 1 && index($1, \"".fig."\") == 1 && $6 > 0 && $6 < 1e300 {if (n == \"\" || $4 < n) {n = $4; e = $6} else if ($4 == n && $6 > e) e = $6} END {print n, e}' '".in."'")
  N0 = real(word(anchor, 1)); E0 = real(word(anchor, 2))
  plot for [i = 1:words(keys)] series(word(keys, i)) u 4:6 w lp lt i ps 0.6 title legend(word(keys, i)), \
       E0 * (x / N0)**-1 w l lc "gray40" dt 2 lw 1.5 title "order 1", E0 * (x / N0)**-2 w l lc "gray40" dt 3 lw 1.5 title "order 2"
}
unset multiplot
