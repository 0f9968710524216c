# Stability map of the bar (examples/stability --map, CSV scene,method,boundary,layout,jitter,seed,
# h_ratio,n,max_growth_rate,failed): the program's table in colour. One panel per end treatment; in a
# panel a row per derivative method and h/dx, a column per layout: uniform, each jitter (the
# largest rate over the seeds) and, apart from them, graded. A cell's colour is its growth rate
# max Re lambda per transit L/c on a log scale (the one colour bar), its value written in it;
# white: no growth, the rate below the program's mark (10 x the noise floor, and at least 1e-8:
# round-off); grey: n/a (a method that refused the layout: sbp2 below its h/dx). The noise floor
# is the largest |rate| of cspm with mirrors on the uniform layout, zero in theory.
# fd reads no kernel: its rows differ with h/dx only through the number of mirror particles.
load "scripts/gnuplot/common.gnuplot"
fl = real(system("awk -F, 'NR > 1 && $2 == \"cspm\" && $3 == \"ghost\" && $4 == \"uniform\" {a = $9 < 0 ? -$9 : $9; if (a > m) m = a} END {print m + 0}' '".in."'"))
if (fl <= 0) {  # no uniform rows (--jitter without 0): a decade below the smallest positive rate
  fl = 0.1 * real(system("awk -F, 'NR > 1 && $9 > 0 && (m == 0 || $9 < m) {m = $9} END {print (m > 0 ? m : 1e-6)}' '".in."'"))
}
thr = 10 * fl > 1e-8 ? 10 * fl : 1e-8
# the cells ($cells: panel, column, row, rate, status 2 growth / 1 none / 0 n/a) and the names
load sprintf("< awk -F, -v thr=%.17g -f scripts/gnuplot/stability_cells.awk '%s'", thr, in)
n = system("awk -F, 'NR == 2 {print $8}' '".in."'")
# the colour scale: whole decades around the growing rates
lo = glo > 0 ? 10**floor(log10(glo)) : thr; hi = ghi > 0 ? 10**ceil(log10(ghi)) : 10 * thr
hi = hi > 10 * lo ? hi : 10 * lo
set logscale cb; set cbrange [lo:hi]; set format cb "10^{%L}"
set palette defined (0 "#fff3c4", 0.35 "#fdae61", 0.7 "#d7301f", 1 "#67000d")
dark(v) = log(v / lo) / log(hi / lo) > 0.6  # white text on the darker cells
cell(v) = v >= 0.0095 ? sprintf("%.2g", v) : sprintf("%.1g", v)
bname(b) = b eq "paper" ? "the paper's one-sided ends" : b eq "ghost" ? "mirror particles at the ends" : b
# the page: the panels side by side, the colour bar at the right, the notes below
# the notes below the panels
dummy = key_add("p", "#bbbbbb", 4, 1.6, 1, 1, sprintf("no growth measured (a rate below %.0e c/L)", thr))
dummy = key_add("p", "#cccccc", 5, 1.6, 1, 1, "n/a: SBP2 needs a larger h/Δx")
dummy = key_add("p", "#ffffff", 1, 0.1, 1, 1, "±J: jittered by up to J Δx")
dummy = key_add("p", "#ffffff", 1, 0.1, 1, 1, "FD: three-point differences")
call "scripts/gnuplot/legend.gnuplot" "rows"
grid_nr = 1; grid_nc = nb
grid_l = 19 * char_w; grid_r = 1 - 14 * char_w; grid_t = 1 - 4.8 * line_h; grid_b = legend_h + 3.2 * line_h
grid_gx = 3 * char_w
set colorbox user origin screen grid_r + 2.5 * char_w, screen grid_b size screen 2.2 * char_w, screen grid_t - grid_b noborder
set cblabel "growth per transit, max Re λ [c/L]" offset -0.5, 0
set multiplot title heading("The bar (Eq. 13): how fast the wave grows, by method, end treatment and layout of the particles", \
    params ne "" ? params : sprintf("%s particles; max Re λ, the largest over the seeds", n)) font ",".(fontsize + 1)
set xrange [-0.5 : ncols - 0.5 + 0.4]; set yrange [ymax + 0.5 : -0.5]
eval xtics_cmd
set xtics scale 0 font ",".(fontsize - 1); set ytics scale 0 font ",".(fontsize - 1)
set xlabel "the layout of the particles" offset 0, 0.3
unset grid; set key noautotitle; unset key  # ($cells has no header row)
set datafile separator whitespace  # the datablock's
set border 0
do for [p = 1:nb] {
  eval panel(1, p)
  if (p == 1) { eval ytics_cmd } else { unset ytics }
  if (p == nb) { set colorbox } else { unset colorbox }
  set title bname(word(bnames, p)) offset 0, -0.5
  unset arrow
  do for [s in seps] { set arrow from graph 0, first real(s) to graph 1, first real(s) nohead lc rgb "#555555" lw 1.5 front }
  plot $cells u ($1 == p && $5 == 2 ? $2 : NaN):3:(0.5):(0.5):4 w boxxy fs solid 1 border lc rgb "#ffffff" fc palette, \
       $cells u ($1 == p && $5 == 1 ? $2 : NaN):3:(0.5):(0.5) w boxxy fs solid 1 border lc rgb "#dddddd" fc rgb "#ffffff", \
       $cells u ($1 == p && $5 == 0 ? $2 : NaN):3:(0.5):(0.5) w boxxy fs solid 1 border lc rgb "#ffffff" fc rgb "#cccccc", \
       $cells u ($1 == p && $5 == 2 && !dark($4) ? $2 : NaN):3:(cell($4)) w labels font ",".(fontsize - 1) tc rgb "#000000", \
       $cells u ($1 == p && $5 == 2 && dark($4) ? $2 : NaN):3:(cell($4)) w labels font ",".(fontsize - 1) tc rgb "#ffffff", \
       $cells u ($1 == p && $5 == 0 ? $2 : NaN):3:("n/a") w labels font ",".(fontsize - 2) tc rgb "#666666"
}
unset colorbox
call "scripts/gnuplot/legend.gnuplot" 0 legend_h
unset multiplot
