# Fig. 2: first derivative of u = 100 sin x, SPH (Eq. 6), CSPM (Eq. 10), MSPH.
load "scripts/gnuplot/common.gnuplot"
set title "Fig. 2: du/dx of u = 100 sin x, at the particles"
set xlabel "x"; set ylabel "du/dx"
ncol = int(system("head -n 1 '".in."' | tr ',' '\n' | wc -l"))
plot in u 1:2 w l lw 2 lc "black", for [c = 3:ncol] in u 1:c w lp pt 7 ps 0.8
