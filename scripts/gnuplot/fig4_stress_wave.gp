# Fig. 4: stress history at the probe (mid-bar): CSPM, modal superposition, exact (images).
load "scripts/gnuplot/common.gnuplot"
set title headline("Fig. 4: stress at the probe, 1 GPa compressive pulse, fixed-free bar")
set xlabel "t [us]"; set ylabel "sigma [GPa]"
plot in u 1:4 w l lw 3 lc "black" t "exact (method of images)", in u 1:2 w l lw 1.5 t label(columnhead(2)), \
     in u 1:3 w l lw 1 dt 2 t "modal sum"
