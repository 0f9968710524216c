# Fig. 3: second derivative of u = (x - 0.5)^4, SPH (Eq. 11), CSPM (Eq. 12), MSPH.
load "scripts/gnuplot/common.gnuplot"
set title "Fig. 3: d2u/dx2 of u = (x - 0.5)^4, at the particles (CSPM is 0 at both ends)"
set xlabel "x"; set ylabel "d2u/dx2"
ncol = int(system("head -n 1 '".in."' | tr ',' '\n' | wc -l"))
plot in u 1:2 w l lw 2 lc "black", for [c = 3:ncol] in u 1:c w lp pt 7 ps 0.8
