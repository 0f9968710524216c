# Observed convergence: error against N (log-log), one panel per figure, one line per
# method and region (ends / interior / near_ends / probe).
load "scripts/gnuplot/common.gnuplot"
set key noautotitle
series(k) = sprintf("< awk -F, '$1\":\"$2\":\"$3 == \"%s\" && $6 > 0' '%s'", k, in)
set multiplot layout 2, 2 title "Convergence under refinement (h = h_ratio * dx shrinks with dx)"
set logscale xy; set format y "%.0e"; set xlabel "N"; set ylabel "max |error| (fig4: relative L1)"
set key outside right font ",8"
do for [fig in "fig2 fig3 fig4 fig5"] {
  keys = system("awk -F, 'NR > 1 && index($1, \"".fig."\") == 1 && !s[$1\":\"$2\":\"$3]++ {printf \"%s:%s:%s \", $1, $2, $3}' '".in."'")
  set title (fig eq "fig5" ? "fig5 (a: both hot, b: insulated)" : fig)
  plot for [k in keys] series(k) u 4:6 w lp pt 7 ps 0.5 t k
}
unset multiplot
