# Shared settings for every plot: PNG, CSV input with a header row, and how the pictures read:
# a title that says in words what is shown, the run's parameters in a smaller second line; the
# legend outside the data (below it, or beside it); both axes labelled, with units; at most
# about six series a panel.
# (scripts/figures draws the pages' smaller copies: it sets width, height and fontsize first)
if (!exists("width")) width = 1100
if (!exists("height")) height = 760
if (!exists("fontsize")) fontsize = 10
# The run's parameters in words (scripts/headline, from the program's summary), for the title's
# second line; scripts/plots and scripts/figures pass them, a plot of CSVs alone (make test)
# has none and says what its CSV holds.
if (!exists("params")) params = ""
# Enhanced text, for the smaller second line ({/*0.8 ...}) and 10^{-4} on log axes: the texts of
# these scripts avoid _ ^ { } @ & ~, and everything read from a CSV (the keys, labels) is noenhanced.
set terminal pngcairo size width,height enhanced font ",".fontsize
set output out
set datafile separator ","
set key autotitle columnhead noenhanced
set grid
# heading(main, p): the title, main in words and p (the parameters) below it, smaller
heading(main, p) = main.(p eq "" ? "" : "\n{/*0.82 ".p."}")
# rows of a CSV (its header left out): N in the titles
rows(file) = int(system("tail -n +2 '".file."' | wc -l"))

# A method as the reader knows it, from the CSV's name (fig4's columns are sigma_<method>_GPa).
method(m) = m eq "sph" ? "SPH" : m eq "cspm" ? "CSPM" : m eq "msph" ? "MSPH" : \
  m eq "sbp" ? "SBP (summation by parts)" : m eq "sbp2" ? "SBP2 (exact for quadratics)" : \
  m eq "fd" ? "three-point differences" : m eq "riemann" ? "Riemann flux (mc limiter)" : m eq "literal" ? "literal sums" : \
  m eq "cspm_virtual" ? "CSPM with virtual points" : m eq "cspm_kernel" ? "CSPM, Eq. 12 weighted by w" : \
  m eq "cspm_ghost" ? "CSPM, mirror particles" : m eq "cspm_paper" ? "CSPM, the paper's ends" : \
  m eq "riemann_first" ? "Riemann flux, no limiter" : m eq "riemann_superbee" ? "Riemann flux, superbee" : \
  m eq "sbp2_uncapped" ? "SBP2 without the cap" : \
  m eq "exact" ? "exact" : m eq "modal" ? "modal sum (100 modes)" : m
# the same, short, for a legend beside a panel
mshort(m) = m eq "sbp" ? "SBP" : m eq "sbp2" ? "SBP2" : m eq "cspm_virtual" ? "CSPM, virtual points" : \
  m eq "cspm_kernel" ? "CSPM, weight w" : m eq "riemann" ? "Riemann, mc limiter" : \
  m eq "riemann_first" ? "Riemann, no limiter" : m eq "riemann_superbee" ? "Riemann, superbee" : method(m)
label(s) = (strlen(s) > 10 && s[1:6] eq "sigma_" && s[strlen(s)-3:strlen(s)] eq "_GPa") ? \
  method(s[7:strlen(s)-4]) : method(s)
# One colour and one point type per method, the same in every picture (cspm_ghost is cspm).
mcolor(m) = m eq "sph" ? "#d62728" : (m eq "cspm" || m eq "cspm_ghost") ? "#1f77b4" : m eq "msph" ? "#2ca02c" : \
  m eq "sbp" ? "#ff7f0e" : m eq "sbp2" ? "#9467bd" : m eq "fd" ? "#8c564b" : m eq "cspm_virtual" ? "#17becf" : \
  m eq "cspm_kernel" ? "#a6a600" : m eq "cspm_paper" ? "#e377c2" : m eq "riemann" ? "#00897b" : \
  m eq "riemann_superbee" ? "#9e9d24" : m eq "riemann_first" ? "#6d4c41" : m eq "literal" ? "#999999" : \
  m eq "exact" ? "#000000" : "#555555"
mpoint(m) = m eq "sph" ? 9 : (m eq "cspm" || m eq "cspm_ghost") ? 7 : m eq "msph" ? 5 : m eq "sbp" ? 13 : \
  m eq "sbp2" ? 11 : m eq "fd" ? 15 : m eq "cspm_virtual" ? 6 : m eq "cspm_kernel" ? 4 : m eq "cspm_paper" ? 8 : \
  m eq "riemann" ? 5 : m eq "riemann_superbee" ? 12 : m eq "riemann_first" ? 10 : m eq "literal" ? 4 : 1
# colname(c): the name of column c of the CSV in, from its header read once (a command a call
# made the plots' check take seconds); the names hold no blanks, so word() splits them
header = system(sprintf("head -n 1 '%s' | tr -d '\\r\\n' | tr ',' ' '", in))
colname(c) = word(header, c)
ncols = words(header)
# Panels laid out by hand, so that one legend can sit below them all (set multiplot layout leaves
# it no room). In screen fractions: line_h, one line of text; char_w, one character. A grid of
# grid_nr x grid_nc panels fills the box grid_l .. grid_r, grid_b .. grid_t, with gaps grid_gx,
# grid_gy between panels for their labels and titles; `eval panel(r, c)` places the next plot in
# row r, column c (from 1, top left).
set encoding utf8  # strlen counts characters (a legend's widths)
line_h = 1.6 * fontsize / height
char_w = 0.7 * fontsize / width
# a page of another size: set width and height, then `eval resize`
resize = "set terminal pngcairo size width, height enhanced font ','.fontsize; set output out; " . \
  "line_h = 1.6 * fontsize / height; char_w = 0.7 * fontsize / width"
grid_nr = 1; grid_nc = 1; grid_gx = 0; grid_gy = 0
grid_l = 0.1; grid_r = 0.97; grid_b = 0.12; grid_t = 0.88
panel_w(nc) = (grid_r - grid_l - (nc - 1) * grid_gx) / nc
panel_h(nr) = (grid_t - grid_b - (nr - 1) * grid_gy) / nr
panel(r, c) = sprintf("set lmargin at screen %.5f; set rmargin at screen %.5f; set tmargin at screen %.5f; set bmargin at screen %.5f", \
  grid_l + (c - 1) * (panel_w(grid_nc) + grid_gx), grid_l + (c - 1) * (panel_w(grid_nc) + grid_gx) + panel_w(grid_nc), \
  grid_t - (r - 1) * (panel_h(grid_nr) + grid_gy), grid_t - (r - 1) * (panel_h(grid_nr) + grid_gy) - panel_h(grid_nr))
# One legend for a page of panels, drawn by hand row after row, left to right (gnuplot's own key
# fills columns first and guesses its text's width): its entries are added with
#   dummy = key_add(kind, colour, pointtype, pointsize, linewidth, dashtype, text)
# kind "l" a line, "p" a point, "lp" both; then `call "scripts/gnuplot/legend.gnuplot" B T` draws
# them, centred in the strip between screen heights B and T, as the page's last plot.
array K_kind[60]; array K_color[60]; array K_pt[60]; array K_ps[60]; array K_lw[60]; array K_dt[60]; array K_text[60]
K_n = 0
key_add(kind, c, pt, ps, lw, dt, t) = (K_n = K_n + 1, K_kind[K_n] = kind, K_color[K_n] = c, K_pt[K_n] = pt, \
  K_ps[K_n] = ps, K_lw[K_n] = lw, K_dt[K_n] = dt, K_text[K_n] = t, K_n)
