# Animation of Fig. 4: the stress pulse travelling along the bar, reflecting at the fixed end
# x = L with the same sign (it doubles there while incident and reflected waves overlap) and
# at the free end x = 0 with the opposite sign (compression comes back as tension), one frame
# per snapshot of examples/fig4_stress_wave --field (CSV t_us,x,sigma_GPa,v,sigma_exact_GPa,
# v_exact: the whole bar, one contiguous block of n rows per snapshot, times increasing).
# Top: sigma(x), the method's (blue; CSPM by default) and the exact solution by the method of
# images (black); bottom: the particle velocity v(x), which doubles at the free end when sigma
# cancels there. One legend below; the run's parameters in the title's second line.
# CSPM's ringing behind each front is dispersion of the discontinuous pulse.
# Out: an animated GIF (gnuplot's gif terminal).
set datafile separator ","
set key noautotitle
# The whole file once into a datablock, two blank lines between snapshots: frame k is then
# block k - 1, read without parsing the others.
load "< awk -F, 'BEGIN {print \"$D << EOD\"} NR > 1 { if (NR > 2 && $1 != t) print \"\\n\"; t = $1; print } END {print \"EOD\"}' '".in."'"
ts = system("awk -F, 'NR == 2 || (NR > 2 && $1 != t) {t = $1; printf \"%s \", t}' '".in."'")
nt = words(ts)
if (nt == 0) { print "anim_bar: no rows in ".in; exit status 1 }
# Fixed axes for the whole animation: the bar's length and the largest |sigma|, |v| anywhere.
L = real(system("awk -F, 'NR > 1 && $2 > m {m = $2} END {print m + 0}' '".in."'"))
smax = real(system("awk -F, 'function a(x) {return x < 0 ? -x : x} NR > 1 {if (a($3) > m) m = a($3); if (a($5) > m) m = a($5)} END {print m + 0}' '".in."'"))
vmax = real(system("awk -F, 'function a(x) {return x < 0 ? -x : x} NR > 1 {if (a($4) > m) m = a($4); if (a($6) > m) m = a($6)} END {print m + 0}' '".in."'"))
smax = smax > 0 ? 1.1 * smax : 1; vmax = vmax > 0 ? 1.1 * vmax : 1
# About 8 s per loop whatever the number of frames (the delay is in 1/100 s, 6 to 60).
delay = int(800 / nt); delay = delay < 6 ? 6 : (delay > 60 ? 60 : delay)
width = 1000; height = 640; fontsize = 11
load "scripts/gnuplot/common.gnuplot"
set terminal gif animate delay delay loop 0 size width, height enhanced font "DejaVuSans,11"
set output out
set datafile separator ","
set key noautotitle
# the method, from the parameters' first words (the CSV does not name it)
mname = params ne "" && strstrt(params, ",") > 0 ? params[1:strstrt(params, ",") - 1] : "computed"
mname = strstrt(mname, "particles") > 0 ? "computed" : mname eq "the Riemann flux" ? "Riemann flux" : mname
dummy = key_add("l", "#000000", 0, 0, 3, 1, "exact (method of images)")
dummy = key_add("l", "#1f77b4", 0, 0, 1.5, 1, mname)
call "scripts/gnuplot/legend.gnuplot" "rows"
grid_nr = 2; grid_nc = 1
grid_l = 9 * char_w; grid_r = 1 - 3 * char_w; grid_t = 1 - 4.6 * line_h; grid_b = legend_h + 2.8 * line_h
grid_gy = 2.6 * line_h
do for [k = 1:nt] {
  set multiplot title heading(sprintf("Fig. 4 in motion: the pulse along the bar, free at x = 0, fixed at x = L;  t = %.2f µs  (frame %d of %d)", \
      real(word(ts, k)), k, nt), params) font ",12"
  set border; set xtics; set ytics; set grid; unset label; unset arrow  # (the legend of the last frame unset them)
  set xrange [0 : L]
  eval panel(1, 1)
  set title "the stress σ (negative: compression)" offset 0, -0.5
  set ylabel "σ [GPa]"; set yrange [-smax : smax]
  set format x ""; unset xlabel
  plot $D index (k - 1) u 2:5 w l lw 3 lc "black", \
       $D index (k - 1) u 2:3 w l lw 1.5 lc rgb "#1f77b4"
  eval panel(2, 1)
  set title "the particle velocity v" offset 0, -0.5
  set ylabel "v [m/s]"; set yrange [-vmax : vmax]
  set format x "%g"; set xlabel "x [m]" offset 0, 0.4
  plot $D index (k - 1) u 2:6 w l lw 3 lc "black", \
       $D index (k - 1) u 2:4 w l lw 1.5 lc rgb "#1f77b4"
  call "scripts/gnuplot/legend.gnuplot" 0 legend_h
  unset multiplot
}
unset output
