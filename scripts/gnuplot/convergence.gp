# Observed convergence (examples/convergence, CSV figure,method,region,n,h_ratio,error,ratio,order):
# the error against N, log-log, one row of two panels per figure present in the CSV
# (--scene-levels 0 leaves out fig4 and fig5), one line per method:
#   Fig. 2 and Fig. 3: the largest error at the two end particles | inside, the particles beyond a
#                      support from the ends (k .. N-1-k, k = ceil(support h/dx); the CSV's rms
#                      and 99th percentile, statistics of a jittered study, are left to the table)
#   Fig. 4: the bar's relative L1 error at the probe, square pulse (fig4) | smooth pulse (fig4s)
#   Fig. 5: the rod's largest error within a support of its ends at t = 2 ms, (a) both ends hot |
#           (b) insulated
# Each row's heading says its smoothing lengths (from the CSV's h_ratio column; 0, the scene's
# own: the bar's 1.2 dx, the rod's 1.5 dx) and, for the rod, its march: the CSV does not record
# --rod-integrator, so the heading says rod_integrator (heun, the study's default, unless given:
# gnuplot -e "rod_integrator='euler'"); the title's second line, the kernel and the layout. A
# row's two panels share their methods, colours and error axis; its legend is below them. What
# is drawn (scripts/gnuplot/convergence_plan.awk): at most six lines a panel, the grey order
# guides (error ~ N^-p, the orders its series reach) included; a series equal to another is drawn
# once and the legend says "(… : the same)" or "(right: = …)"; one close to another has open,
# larger points; the methods of leave_out, and a point of a single particle inside far below the
# rest (Fig. 2's SBP2 at N = 11, exact by symmetry), are named in the note below the rows. Levels
# whose run blew up (error inf) are left out.
load "scripts/gnuplot/common.gnuplot"
if (!exists("rod_integrator")) rod_integrator = "heun"
leave_out = "sbp2_uncapped riemann_first"  # the uncapped sbp2, a control; the first-order Riemann flux
support = strstrt(params, "quintic") > 0 ? 3 : 2   # the kernel's, for the particles inside
sym = strstrt(params, "uniform layout") > 0 ? ", exact by symmetry" : ""
load sprintf("< awk -F, -v S=%d -v out='%s' -v sym='%s' -f scripts/gnuplot/convergence_plan.awk '%s'", support, leave_out, sym, in)
nfig = NF
# the note below the rows, in lines of about 130 characters (words kept whole)
note = NOTE
nnote = note eq "" ? 0 : int(system(sprintf("printf '%%s' \"%s\" | fold -s -w 130 | awk 'END {print NR}'", note)))
note = nnote > 0 ? system(sprintf("printf '%%s' \"%s\" | fold -s -w 130", note)) : ""
# a row's heading: the figure, what its rows measure, its smoothing lengths (and the rod's march)
march(s) = s eq "heun" ? "Heun's method in time" : s eq "euler" ? "forward Euler in time" : s
rhead(i) = RF[i] eq "fig2" ? "Fig. 2, du/dx of u = 100 sin x: ".RH[i] : \
           RF[i] eq "fig3" ? "Fig. 3, d²u/dx² of u = (x − 0.5)⁴: ".RH[i] : \
           RF[i] eq "fig4" ? "Fig. 4, the bar, the relative L1 error of σ at mid-bar: ".RH[i] : \
           sprintf("Fig. 5, the rod at t = 2 ms, %s: %s", march(rod_integrator), RH[i])
ptitle(f, side) = f eq "fig2" || f eq "fig3" ? (side == 1 ? "at the two end particles" : "inside: the particles beyond a support from the ends") : \
                  f eq "fig4" ? (side == 1 ? "the square pulse (the paper's)" : "the smooth pulse") : \
                  (side == 1 ? "(a) T = 1 at both ends" : "(b) T = 1 at x = 0, insulated at x = L")
ylab(f) = f eq "fig4" ? "relative L1 error at mid-bar" : f eq "fig5" ? "largest |T − T_{exact}| near the ends" : "largest |estimate − exact|"
# a method's points: open and larger when it lies close to another (RO), as its legend entry
isopen(i, m) = strstrt(" ".RO[i]." ", " ".m." ") > 0
ptype(i, m) = isopen(i, m) && mpoint(m) % 2 == 1 ? mpoint(m) - 1 : mpoint(m)
psize(i, m) = isopen(i, m) ? 1.3 : 0.8
gdash(p) = p == 1 ? 2 : p == 2 ? 3 : 4   # a guide: order 1 dashed, 2 dotted, 3 dash-dot
kname(m) = m eq "cspm_virtual" ? "CSPM with virtual points" : m eq "cspm_kernel" ? "CSPM, Eq. 12 weighted by w" : mshort(m)
# row i's legend (below its panels): its methods, with what lies on what, then its guides
row_keys(i) = sprintf('K_n = 0; do for [j = KS[%d] + 1:KS[%d] + KN[%d]] { if (KM[j][1:6] eq "order ") { dummy = key_add("l", "#777777", 0, 0, 1.5, gdash(int(KM[j][7:])), KM[j].KT[j]) } else { dummy = key_add("lp", mcolor(KM[j]), ptype(%d, KM[j]), psize(%d, KM[j]), 1.5, 1, kname(KM[j]).KT[j]) } }', i, i, i, i, i)
key_l = 0.01; key_r = 0.99
krows = 0  # the most rows a row's legend takes (the page's width sets them, not its height)
do for [i = 1:nfig] { eval row_keys(i); call "scripts/gnuplot/legend.gnuplot" "rows" key_l key_r; krows = k_rows > krows ? k_rows : krows }
# the page: a row of about 300 pixels per figure at the page's width, and the note
height = int(width * (0.09 + 0.37 * nfig) + (nnote + 0.5) * 1.6 * fontsize)
eval resize
lh = (krows + 0.6) * line_h
grid_nr = nfig; grid_nc = 2
below = 2.3 * line_h   # a panel's tic labels and axis label
grid_l = 10 * char_w; grid_r = 1 - 2.5 * char_w; grid_t = 1 - 6.2 * line_h
grid_b = below + lh + (nnote > 0 ? (nnote + 1.2) * line_h : 0.3 * line_h)
grid_gx = 10 * char_w; grid_gy = below + lh + 3.6 * line_h
set multiplot title heading("Convergence: the error against the number of particles N as h shrinks with Δx", \
    (params ne "" ? params."; " : "")."h/Δx fixed in each row, as its heading says; every error is dimensionless") font ",".(fontsize + 1)
do for [i = 1:nfig] {
  f = RF[i]
  top = grid_t - (i - 1) * (panel_h(grid_nr) + grid_gy)
  do for [side = 1:2] {
    p = 2 * (i - 1) + side
    ms = PM[p]; gs = PG[p]; N0 = PN0[p]; E0 = PE0[p]; b0 = PB[p]
    # (the legend below the row before unset these)
    set border; set tics; set grid; unset key; set key noautotitle; unset label; unset arrow
    set logscale xy; set format y "10^{%L}"; set format x "%g"
    set xlabel "particles N" offset 0, 0.4
    set yrange [RLO[i] / 3 : RHI[i] * 3]
    set xrange [RN0[i] / 1.25 : RN1[i] * 1.25]
    eval panel(i, side)
    # the row's heading, above its two panels' titles
    if (side == 1) { set label 1 rhead(i) at screen (grid_l + grid_r) / 2, screen top + 2.4 * line_h center noenhanced font sprintf(",%g", fontsize + 0.5) }
    set title ptitle(f, side) offset 0, -0.5
    set ylabel (side == 1 ? ylab(f) : "") offset 1, 0
    nm = words(ms); ng = words(gs)
    # (an empty iteration still evaluates its style: a panel without guides plots none)
    if (nm == 0) {
      plot NaN notitle
    } else { if (ng == 0) {
      plot for [k = 1:nm] $CONV index (b0 + k - 1) u 1:2 w lp lw 1.5 ps psize(i, word(ms, k)) \
             pt ptype(i, word(ms, k)) lc rgb mcolor(word(ms, k)) notitle
    } else {
      plot for [k = 1:nm] $CONV index (b0 + k - 1) u 1:2 w lp lw 1.5 ps psize(i, word(ms, k)) \
             pt ptype(i, word(ms, k)) lc rgb mcolor(word(ms, k)) notitle, \
           for [g = 1:ng] E0 * (x / N0)**(-real(word(gs, g))) w l lc rgb "#777777" dt gdash(int(word(gs, g))) lw 1.5 notitle
    } }
  }
  # the row's legend, below its panels' axis labels
  bot = top - panel_h(grid_nr) - below
  eval row_keys(i); call "scripts/gnuplot/legend.gnuplot" bot - lh bot key_l key_r
}
if (nnote > 0) {
  unset label; unset arrow
  set label 1 note at screen grid_l, screen (nnote + 0.3) * line_h left noenhanced font sprintf(",%g", fontsize - 0.5)
  set lmargin at screen 0.01; set rmargin at screen 0.99; set bmargin at screen 0; set tmargin at screen 0.01
  plot NaN notitle
}
unset multiplot
