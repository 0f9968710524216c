# Fig. 2: first derivative at the particles, SPH (Eq. 6), CSPM (Eq. 10), MSPH, SBP, and with
# --virtual K CSPM with virtual points; the black line is the exact derivative. The CSV does
# not say which --function made it (the paper's u = 100 sin x by default).
load "scripts/gnuplot/common.gnuplot"
set title headline(sprintf("Fig. 2: du/dx at the N = %d particles", rows(in)))."\n(exact: black line)"
set xlabel "x"; set ylabel "du/dx"
ncol = int(system("head -n 1 '".in."' | tr ',' '\n' | wc -l"))
plot in u 1:2 w l lw 2 lc "black" t "exact", for [c = 3:ncol] in u 1:c w lp pt 7 ps 0.8 t label(columnhead(c))
