# Shared settings for every plot: PNG, CSV input with a header row.
# (scripts/figures draws the pages' smaller copies: it sets width, height and fontsize first)
if (!exists("width")) width = 1100
if (!exists("height")) height = 760
if (!exists("fontsize")) fontsize = 10
set terminal pngcairo size width,height noenhanced font ",".fontsize
set output out
set datafile separator ","
set key autotitle columnhead
set grid
# Legends: a CSV column's name as the reader knows the method (the column name where unknown).
# fig4's columns are sigma_<method>_GPa.
method(m) = m eq "sph" ? "SPH" : m eq "cspm" ? "CSPM" : m eq "msph" ? "MSPH" : \
  m eq "sbp" ? "SBP (summation by parts)" : m eq "sbp2" ? "SBP2 (exact for quadratics)" : \
  m eq "fd" ? "three-point differences" : m eq "riemann" ? "Riemann flux" : m eq "literal" ? "literal sums" : \
  m eq "cspm_virtual" ? "CSPM with virtual points" : m eq "cspm_kernel" ? "CSPM, Eq. 12 weight w" : \
  m eq "cspm_ghost" ? "CSPM, mirror particles" : m eq "cspm_paper" ? "CSPM, the paper's ends" : \
  m eq "riemann_first" ? "Riemann flux, first order" : m eq "riemann_superbee" ? "Riemann flux, superbee" : \
  m eq "sbp2_uncapped" ? "SBP2 without the cap" : \
  m eq "exact" ? "exact" : m eq "modal" ? "modal sum (100 modes)" : m
label(s) = (strlen(s) > 10 && s[1:6] eq "sigma_" && s[strlen(s)-3:strlen(s)] eq "_GPa") ? \
  method(s[7:strlen(s)-4]) : method(s)
# rows of a CSV (its header left out): N in the titles
rows(file) = int(system("tail -n +2 '".file."' | wc -l"))
# The title: the first line the program printed, when the caller passes it (summary="...";
# scripts/plots and scripts/figures do, with its "; " turned into line breaks), else the
# script's own (a plot of CSVs alone, as make test draws them, knows only what they hold).
if (!exists("summary")) summary = ""
headline(own) = summary eq "" ? own : summary
