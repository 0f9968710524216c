# Animation of Fig. 5: the rod warming up, one frame per output time of examples/fig5_heat
# (CSV case,t,x,T,T_exact, one block per case and time, times increasing within a case;
# scripts/plots asks for 40 times, log-spaced from 1e-5 to 0.02 s). Left: T = 1 at both ends
# (Fig. 5a); right: T = 1 at x = 0, insulated at x = L (Fig. 5b). Black line: the Fourier series;
# red points: the method's (CSPM by default) at the particles; thin grey line: the previous
# frame's exact profile, to see how far the heat moved between frames. One legend below; the
# run's parameters in the title's second line. Out: an animated GIF (gnuplot's gif terminal).
set datafile separator ","
set key noautotitle
# The whole file once into a datablock, two blank lines between blocks (case, t): frame k of
# case number j is then block (j - 1) * nt + k - 1, read without parsing the other blocks.
load "< awk -F, 'BEGIN {print \"$D << EOD\"} NR > 1 { if (NR > 2 && ($1 != c || $2 != t)) print \"\\n\"; c = $1; t = $2; print } END {print \"EOD\"}' '".in."'"
cases = system("awk -F, 'NR > 1 && !s[$1]++ {printf \"%s \", $1}' '".in."'")
c1 = word(cases, 1)
ts = system("awk -F, -v c=".c1." 'NR > 1 && $1 == c && !s[$2]++ {printf \"%s \", $2}' '".in."'")
nt = words(ts); nc = words(cases)
if (nt == 0) { print "anim_rod: no rows in ".in; exit status 1 }
L = real(system("awk -F, 'NR > 1 && $3 > m {m = $3} END {print m + 0}' '".in."'"))
casetitle(cs) = cs eq "both-hot" ? "(a) T = 1 at both ends" : (cs eq "insulated" ? "(b) T = 1 at x = 0, insulated at x = L" : cs)
# About 8 s per loop whatever the number of frames (the delay is in 1/100 s, 6 to 60).
delay = int(800 / nt); delay = delay < 6 ? 6 : (delay > 60 ? 60 : delay)
width = 600 * nc; height = 500; fontsize = 11
load "scripts/gnuplot/common.gnuplot"
set terminal gif animate delay delay loop 0 size width, height enhanced font "DejaVuSans,11"
set output out
set datafile separator ","
set key noautotitle
# the method, from the parameters' first words (the CSV does not name it)
mname = params ne "" && strstrt(params, ",") > 0 ? params[1:strstrt(params, ",") - 1] : "computed"
mname = strstrt(mname, "particles") > 0 ? "computed" : mname
dummy = key_add("l", "#000000", 0, 0, 2.5, 1, "exact (Fourier series)")
dummy = key_add("p", "#d62728", 7, 1, 1, 1, mname." at the particles")
dummy = key_add("l", "#999999", 0, 0, 1, 1, "exact at the previous frame")
call "scripts/gnuplot/legend.gnuplot" "rows"
grid_nr = 1; grid_nc = nc
grid_l = 10 * char_w; grid_r = 1 - 3 * char_w; grid_t = 1 - 5 * line_h; grid_b = legend_h + 2.8 * line_h
grid_gx = 12 * char_w
do for [k = 1:nt] {
  set multiplot title heading(sprintf("Fig. 5 in motion: the rod warming up, t = %.3g ms   (frame %d of %d)", 1e3 * real(word(ts, k)), k, nt), \
      params) font ",12"
  set border; set xtics; set ytics; set grid; unset label; unset arrow  # (the legend of the last frame unset them)
  set xlabel "x [m]" offset 0, 0.4; set ylabel "temperature T (dimensionless)"
  set xrange [0 : L]; set yrange [-0.02 : 1.05]
  do for [j = 1:nc] {
    eval panel(1, j)
    set title casetitle(word(cases, j)) offset 0, -0.5
    b = (j - 1) * nt + k - 1
    plot $D index (k > 1 ? b - 1 : b) u 3:5 w l lw 1 lc "gray60", \
         $D index b u 3:5 w l lw 2.5 lc "black", \
         $D index b u 3:4 w p pt 7 ps 1 lc rgb "#d62728"
  }
  call "scripts/gnuplot/legend.gnuplot" 0 legend_h
  unset multiplot
}
unset output
