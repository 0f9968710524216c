# Fig. 3: second derivative at the particles, SPH (Eq. 11), CSPM (Eq. 12), MSPH, and with
# --virtual K CSPM with virtual points; the black line is the exact derivative. The CSV does
# not say which --function made it (the paper's u = (x - 0.5)^4 by default).
load "scripts/gnuplot/common.gnuplot"
# The paper's artifact, when it is there: CSPM (column 4) 0 at both end particles where the
# exact value (column 2) is not.
e_first = real(system("awk -F, 'NR == 2 {print $2}' '".in."'"))
e_last = real(system("tail -n 1 '".in."' | cut -d, -f2"))
c_first = real(system("awk -F, 'NR == 2 {print $4}' '".in."'"))
c_last = real(system("tail -n 1 '".in."' | cut -d, -f4"))
e_end = (abs(e_first) > abs(e_last) ? abs(e_first) : abs(e_last))
zero = (e_end > 0 && abs(c_first) <= 1e-9 * e_end && abs(c_last) <= 1e-9 * e_end)
set title headline(sprintf("Fig. 3: d2u/dx2 at the N = %d particles", rows(in)))."\n(exact: black line)".(zero ? "; CSPM is 0 at both ends" : "")
set xlabel "x"; set ylabel "d2u/dx2"
ncol = int(system("head -n 1 '".in."' | tr ',' '\n' | wc -l"))
plot in u 1:2 w l lw 2 lc "black" t "exact", for [c = 3:ncol] in u 1:c w lp pt 7 ps 0.8 t label(columnhead(c))
