# Stability map of the bar (examples/stability --map): the largest growth rate max Re lambda, per
# transit L/c, against the jitter of the layout, log scale. One panel per derivative method (rows)
# and end treatment (columns), one colour per h/dx: a line through the largest rate over the seeds,
# the seeds as small dots, the graded layout as a diamond left of jitter 0. Rates below the noise
# floor (the largest |rate| of cspm with mirrors on the uniform layout, zero in theory) are drawn
# at the floor (grey line); the dashed grey line is 10 x floor, above which the program marks a row.
# fd reads no kernel: its curves differ with h/dx only through the number of mirror particles.
load "scripts/gnuplot/common.gnuplot"
set key noautotitle
methods = system("awk -F, 'NR > 1 && !s[$2]++ {printf \"%s \", $2}' '".in."'")
ends = system("awk -F, 'NR > 1 && !s[$3]++ {printf \"%s \", $3}' '".in."'")
hs = system("awk -F, 'NR > 1 && !s[$7]++ {printf \"%s \", $7}' '".in."'")
n = system("awk -F, 'NR == 2 {print $8}' '".in."'")
fl = real(system("awk -F, 'NR > 1 && $2 == \"cspm\" && $3 == \"ghost\" && $4 == \"uniform\" {a = $9 < 0 ? -$9 : $9; if (a > m) m = a} END {print m + 0}' '".in."'"))
flname = "noise floor"
if (fl <= 0) {  # no uniform rows (--jitter without 0): a decade below the smallest positive rate
  fl = 0.1 * real(system("awk -F, 'NR > 1 && $9 > 0 && (m == 0 || $9 < m) {m = $9} END {print (m > 0 ? m : 1e-6)}' '".in."'"))
  flname = "no uniform rows, clipped at"
}
# (a row "nan" is a method that refused the layout, sbp2 below its h/dx: no point, and not the top)
top = real(system("awk -F, 'NR > 1 && $9 ~ /^-?[0-9]/ && $9 > m {m = $9} END {print m + 0}' '".in."'"))
top = top > 100 * fl ? 3 * top : 300 * fl
graded_x = -0.06
# The rows of method m, ends b, h/dx h that are not graded: jitter, rate clipped at the floor fl;
# lines (all = 0) the largest over the seeds per jitter, or (all = 1) every seed.
rows(m, b, h, all) = sprintf("< awk -F, -v m=%s -v b=%s -v h=%s -v f=%.17g -v all=%d 'BEGIN {print \"jitter,rate\"} NR > 1 && $2 == m && $3 == b && $7 == h && $4 != \"graded\" { r = $9 > f ? $9 : f; if (all) print $5 \",\" r; else { if (!($5 in best)) { order[++k] = $5; best[$5] = r } else if (r > best[$5]) best[$5] = r } } END { for (i = 1; i <= k; ++i) print order[i] \",\" best[order[i]] }' '%s'", m, b, h, fl, all, in)
graded(m, b, h) = sprintf("< awk -F, -v m=%s -v b=%s -v h=%s -v f=%.17g 'BEGIN {print \"jitter,rate\"} NR > 1 && $2 == m && $3 == b && $7 == h && $4 == \"graded\" {print %g \",\" ($9 > f ? $9 : f)}' '%s'", m, b, h, fl, graded_x, in)
set terminal pngcairo size int(1300 * width / 1100), int((330 * words(methods) + 90) * width / 1100) noenhanced font ",".fontsize
set output out
set multiplot layout words(methods), words(ends) \
    title sprintf("Bar (Eq. 13): largest growth rate max Re lambda against jitter (examples/stability --map, n = %s); %s %.1e", n, flname, fl)
set logscale y
set format y "%.0e"
set yrange [fl / 2 : top]
set xrange [graded_x - 0.04 : 0.5]
set xtics ("graded" graded_x, "0" 0, "0.1" 0.1, "0.2" 0.2, "0.3" 0.3, "0.4" 0.4, "0.5" 0.5)
set xlabel "jitter [mean spacings]"
set ylabel "max Re lambda [c/L]"
set key outside right top font ",8" samplen 2
do for [m in methods] {
  do for [b in ends] {
    set title sprintf("%s, %s ends", m, b)
    plot fl w l lc "gray" lw 1 t "floor", 10 * fl w l lc "gray" dt 2 t "10 x floor", \
         for [i = 1:words(hs)] rows(m, b, word(hs, i), 0) u 1:2 w lp lc i lw 1.5 pt 7 ps 0.7 t sprintf("h/dx = %g", real(word(hs, i))), \
         for [i = 1:words(hs)] rows(m, b, word(hs, i), 1) u 1:2 w p lc i pt 6 ps 0.4 notitle, \
         for [i = 1:words(hs)] graded(m, b, word(hs, i)) u 1:2 w p lc i pt 13 ps 1.1 notitle
  }
}
unset multiplot
