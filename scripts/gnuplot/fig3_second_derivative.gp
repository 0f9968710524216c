# Fig. 3: second derivative of u = (x - 0.5)^4, SPH (Eq. 11), CSPM (Eq. 12), MSPH.
load "scripts/gnuplot/common.gnuplot"
# The paper's artifact, when it is there: CSPM (column 4) exactly 0 at both end particles.
c_first = real(system("awk -F, 'NR == 2 {print $4}' '".in."'"))
c_last = real(system("tail -n 1 '".in."' | cut -d, -f4"))
zero = (abs(c_first) < 1e-9 && abs(c_last) < 1e-9)
set title "Fig. 3: d2u/dx2 of u = (x - 0.5)^4, at the particles".(zero ? " (CSPM is 0 at both ends)" : "")
set xlabel "x"; set ylabel "d2u/dx2"
ncol = int(system("head -n 1 '".in."' | tr ',' '\n' | wc -l"))
plot in u 1:2 w l lw 2 lc "black", for [c = 3:ncol] in u 1:c w lp pt 7 ps 0.8
