# The cells of the stability map (stability_map.gp) from examples/stability --map's CSV
# (scene,method,boundary,layout,jitter,seed,h_ratio,n,max_growth_rate,failed), as gnuplot commands:
#   $cells: one line a cell: panel (boundary, from 1), column x, row y, rate, status
#           (2 growth: rate above thr; 1 none; 0 n/a: the method refused the layout, or a row's
#           eigenvalues failed, its column failed not empty),
#           the rate the largest over the seeds
#   nb, bnames: the panels' boundaries; xtics_cmd, ytics_cmd: the columns' and rows' names;
#   ncols, ymax; glo, ghi: the smallest and largest growing rates (0 when none);
#   seps: the rows between two methods' groups, for the lines that part them.
# Columns: uniform, the jitters in increasing order, then graded, 0.4 apart from the rest.
# Rows: the methods in the CSV's order, each its h/dx in the CSV's order, 0.35 between methods.
NR == 1 { next }
# A method that closes its ends itself (boundary "own": sbp, sbp2) is the same under either end
# treatment: drawn in both panels.
$3 == "own" { cell("paper"); cell("ghost"); next }
{ cell($3) }
function cell(b) {
  m = $2; lay = $4; h = $7; r = $9
  if (!(m in mi)) { mi[m] = ++nm; mname[nm] = m }
  if (!(h in hix)) { hix[h] = ++nh; hname[nh] = h }
  if (!(b in bix)) { bix[b] = ++nb; bname[nb] = b }
  if (lay == "uniform") c = "uniform"
  else if (lay == "graded") c = "graded"
  else { c = $5 + 0; if (!(c in jseen)) { jseen[c] = 1; jl[++nj] = c } }
  if (lay == "uniform") hasu = 1
  if (lay == "graded") hasg = 1
  k = b SUBSEP m SUBSEP h SUBSEP c
  seen[k] = 1
  if (r ~ /nan/) na[k] = 1
  else if (!(k in best) || r + 0 > best[k]) best[k] = r + 0
}
END {
  for (i = 2; i <= nj; ++i) for (q = i; q > 1 && jl[q - 1] > jl[q]; --q) { t = jl[q]; jl[q] = jl[q - 1]; jl[q - 1] = t }
  nc = 0
  if (hasu) { col[++nc] = "uniform"; cx[nc] = nc - 1; cl[nc] = "uniform" }
  for (i = 1; i <= nj; ++i) { col[++nc] = jl[i]; cx[nc] = nc - 1; cl[nc] = sprintf("±%g", jl[i]) }
  if (hasg) { col[++nc] = "graded"; cx[nc] = nc - 1 + 0.4; cl[nc] = "graded" }
  print "$cells << EOD"
  glo = 0; ghi = 0
  for (p = 1; p <= nb; ++p) for (a = 1; a <= nm; ++a) for (e = 1; e <= nh; ++e) {
    y = (a - 1) * nh + (e - 1) + (a - 1) * 0.35
    for (i = 1; i <= nc; ++i) {
      k = bname[p] SUBSEP mname[a] SUBSEP hname[e] SUBSEP col[i]
      if (!(k in seen)) continue
      if (k in best) {
        v = best[k]; s = v > thr ? 2 : 1
        if (s == 2) { if (glo == 0 || v < glo) glo = v; if (v > ghi) ghi = v }
      } else { v = 0; s = 0 }
      printf "%d %g %g %.6g %d\n", p, cx[i], y, v, s
    }
  }
  print "EOD"
  printf "nb = %d; ncols = %d; ymax = %g; glo = %.6g; ghi = %.6g\n", nb, nc, (nm - 1) * nh + nh - 1 + (nm - 1) * 0.35, glo, ghi
  printf "bnames = \""; for (p = 1; p <= nb; ++p) printf "%s%s", (p > 1 ? " " : ""), bname[p]; print "\""
  printf "xtics_cmd = \"set xtics ("; for (i = 1; i <= nc; ++i) printf "%s'%s' %g", (i > 1 ? ", " : ""), cl[i], cx[i]; print ")\""
  printf "ytics_cmd = \"set ytics ("
  for (a = 1; a <= nm; ++a) for (e = 1; e <= nh; ++e)
    printf "%s'%s, h/Δx = %s' %g", (a + e > 2 ? ", " : ""), nicename(mname[a]), hname[e], (a - 1) * nh + (e - 1) + (a - 1) * 0.35
  print ")\""
  printf "seps = \""; for (a = 2; a <= nm; ++a) printf "%s%g", (a > 2 ? " " : ""), (a - 1) * nh - 0.5 + (a - 1) * 0.35 - 0.175; print "\""
}
function nicename(m) { return m == "cspm" ? "CSPM" : m == "fd" ? "FD" : m == "sbp" ? "SBP" : m == "sbp2" ? "SBP2" : m }
