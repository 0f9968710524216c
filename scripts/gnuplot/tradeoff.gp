# Work-precision diagram of examples/tradeoff: error against wall time, log-log, one panel per
# scene (bar, rod). One series per method/boundary/integrator: the colour is the boundary and
# integrator, the dash the method (cspm solid, fd dashed, literal dotted), the point type h/dx;
# a line joins the particle counts n of one setting. Runs that blew up (error = inf) are grey
# crosses along the top of the panel, at the time they took to stop.
load "scripts/gnuplot/common.gnuplot"
scenes = system("awk -F, 'NR > 1 && !seen[$1]++ {printf \"%s \", $1}' '".in."'")
set multiplot layout words(scenes), 1 title "Work-precision: error against wall time (examples/tradeoff; lines join n)"
set logscale xy
set format xy "%g"
set xlabel "wall time per run [s]"
set key outside right top spacing 0.9 samplen 2
# For scene s, one word per series (a method/boundary/integrator/h setting with a finite error):
# field col of its first row; or (col = 0) its colour, numbering the boundary/integrator pairs in
# order of appearance; (col = -1) its point type index, numbering the h/dx values likewise;
# (col = -2) 1 if it is the first series of its method/boundary/integrator (it gets the key entry).
prog = 'NR > 1 && $1 == s && $12 == 0 { c = $3 " " $4; if (!(c in ci)) ci[c] = ++nc; if (!($6 in hi)) hi[$6] = ++nh; k = $2 " " c " " $6; if (!(k in seen)) { seen[k] = 1; f = !(($2 " " c) in first); first[$2 " " c] = 1; printf "%s ", (col == 0 ? ci[c] : col == -1 ? hi[$6] : col == -2 ? f : $col) } }'
pts = "7 5 9 11 13 4 6 8 10 12"  # point types, one per h/dx
dash(m) = m eq "cspm" ? 1 : m eq "fd" ? 2 : 3
series(s, col) = system(sprintf("awk -F, -v s=%s -v col=%d '%s' '%s'", s, col, prog, in))
rows(s, m, b, g, h) = sprintf("< awk -F, -v s=%s -v m=%s -v b=%s -v g=%s -v h=%s 'BEGIN {print \"wall_s,error\"} NR > 1 && $1 == s && $2 == m && $3 == b && $4 == g && $6 \"\" == h \"\" && $12 == 0 {print $9 \",\" $11}' '%s'", s, m, b, g, h, in)
do for [s in scenes] {
  M = series(s, 2); B = series(s, 3); G = series(s, 4); H = series(s, 6); C = series(s, 0); P = series(s, -1); F = series(s, -2)
  hs = system(sprintf("awk -F, -v s=%s 'NR > 1 && $1 == s && $12 == 0 && !seen[$6]++ {printf \"%%s \", $6}' '%s'", s, in))
  top = 3 * real(system(sprintf("awk -F, -v s=%s 'NR > 1 && $1 == s && $12 == 0 && $11 > m {m = $11} END {print m + 0}' '%s'", s, in)))
  blown = sprintf("< awk -F, -v s=%s 'BEGIN {print \"wall_s\"} NR > 1 && $1 == s && $12 == 1 {print $9}' '%s'", s, in)
  t = real(system(sprintf("awk -F, -v s=%s 'NR > 1 && $1 == s {print $14; exit}' '%s'", s, in)))
  set title (s eq "bar" ? sprintf("bar: relative L1 error of sigma at mid-bar over [0, %g us]", t * 1e6) \
                        : sprintf("%s: max |T - T_exact| at t = %g s", s, t))
  set ylabel "error"
  plot for [k = 1:words(M)] rows(s, word(M, k), word(B, k), word(G, k), word(H, k)) u 1:2 w lp lw 1.5 ps 1 \
         lc int(word(C, k)) dt dash(word(M, k)) pt int(word(pts, int(word(P, k)))) \
         t (word(F, k) eq "1" ? word(M, k)." ".word(B, k)." ".word(G, k) : ""), \
       for [j = 1:words(hs)] keyentry w p pt int(word(pts, j)) lc "black" \
         t (word(hs, j) eq "nan" ? "fd (no h)" : sprintf("h/dx = %.3g", real(word(hs, j)))), \
       blown u 1:(top) w p pt 2 ps 1.2 lc "gray" t "blew up (x: time to stop)"
}
unset multiplot
