# What convergence.gp draws, from examples/convergence's CSV (figure,method,region,n,h_ratio,
# error,ratio,order), as gnuplot commands it loads:
#   awk -F, -v S=2 -v out="sbp2_uncapped riemann_first" -v sym=", exact by symmetry" \
#     -f scripts/gnuplot/convergence_plan.awk CSV
# S: the kernel's support in h (2: cubic, Wendland C2; 3: quintic); out: the methods left out of
# the picture (named in its note); sym: words after "the middle one" in the note (", exact by
# symmetry" on a uniform layout). A row a figure present in the CSV, two panels a row:
#   Fig. 2, Fig. 3: the largest error at the two end particles | inside (the particles k .. N-1-k,
#                   k = ceil(S h/dx): beyond a support from the ends)
#   Fig. 4: the bar's relative L1 error at mid-bar, square pulse (fig4) | smooth pulse (fig4s)
#   Fig. 5: the rod's largest error within a support of its ends, (a) fig5a | (b) fig5b
# A point is kept when its error is finite and above 0 (a run that grew is inf), but for one of
# Figs. 2-3 inside with a single particle there (the middle one, which can be exact by symmetry)
# and an error a thousand times below the series' next: it would stretch the axis, and goes into
# the note instead. In a panel, a series equal to an earlier one at every N (to 1e-6, relative:
# the same line on the page; round-off parts them) is not drawn, and the legend says so; one
# within a factor 1.5 of an earlier one at every N is drawn with open, larger points (both stay
# visible, in both panels of the row alike). Orders: a grey guide ~ N^-p for each p = 1, 2, 3
# that a drawn series reaches at its finest level (within 0.3), the commonest first (a tie: the
# lower p), as many as leave six lines a panel at most; anchored at the panel's largest error at
# its smallest N.
# Writes:
#   $CONV      a block a drawn series ("N,error"), panel after panel, in the order of PM
#   NF         the rows; RF[i] its figure (fig2 .. fig5), RH[i] its smoothing lengths in words,
#              RLO, RHI, RN0, RN1 its error and N ranges, RO[i] its methods drawn with open points
#   PF[k], PR[k], PM[k], PG[k], PB[k], PN0[k], PE0[k]: panel k = 2 (i - 1) + side: its CSV
#              figure and region, its drawn methods, its guides' orders, its first block in
#              $CONV, its guides' anchor (N, error)
#   KN[i], KS[i], KM[j], KT[j]: row i's legend, entries KS[i] + 1 .. KS[i] + KN[i]; KM a method
#              (drawn with its style) or "order P" (a guide), KT[j] a note after its name
#   NOTE       what the picture leaves out, in words ("" when nothing)
function ceil(x) { return x == int(x) ? x : (x > 0 ? int(x) + 1 : int(x)) }
function add(list, w) { return list == "" ? w : list " " w }
function join(list, w) { return list == "" ? w : list "; " w }
function has(list, w) { return index(" " list " ", " " w " ") > 0 }
function short(m) {
  return m == "cspm_virtual" ? "virtual points" : m == "cspm_kernel" ? "weight w" : m == "sph" ? "SPH" : \
    m == "cspm" || m == "cspm_ghost" ? "CSPM" : m == "msph" ? "MSPH" : m == "sbp" ? "SBP" : m == "sbp2" ? "SBP2" : \
    m == "fd" ? "three-point differences" : m == "cspm_paper" ? "the paper's ends" : m
}
function name(m) {  # as in a note
  return m == "riemann_first" ? "the Riemann flux without a limiter" : m == "sbp2_uncapped" ? "SBP2 without the cap" : \
    m == "cspm_virtual" ? "CSPM with virtual points" : m == "cspm_kernel" ? "CSPM weighted by w" : short(m)
}
function q(s) { gsub(/"/, "", s); return "\"" s "\"" }
BEGIN {
  if (S == "") S = 2
  nrow = split("fig2 fig3 fig4 fig5", fig, " ")
  lf["fig2"] = "fig2"; lr["fig2"] = "ends";      rf["fig2"] = "fig2";  rr["fig2"] = "interior"
  lf["fig3"] = "fig3"; lr["fig3"] = "ends";      rf["fig3"] = "fig3";  rr["fig3"] = "interior"
  lf["fig4"] = "fig4"; lr["fig4"] = "probe";     rf["fig4"] = "fig4s"; rr["fig4"] = "probe"
  lf["fig5"] = "fig5a"; lr["fig5"] = "near_ends"; rf["fig5"] = "fig5b"; rr["fig5"] = "near_ends"
  # the scenes' own h/dx (h_ratio 0 in the CSV): examples/scenes/bar.hpp and rod.hpp
  defh["fig4"] = 1.2; defh["fig4s"] = 1.2; defh["fig5a"] = 1.5; defh["fig5b"] = 1.5
  note = ""
}
NR > 1 {
  f = $1; m = $2; r = $3; n = $4 + 0; h = $5 + 0; e = $6 + 0
  present[f] = 1
  if (!(f SUBSEP m in hseen)) {
    hseen[f, m] = 1
    hh[f, m] = h > 0 ? h : defh[f]
    mlist[f] = add(mlist[f], m)
  }
  if (has(out, m)) { if (!(m in outnamed)) { outnamed[m] = 1; outf[m] = f } ; next }
  if (!(e > 0 && e < 1e300)) next
  key = f SUBSEP r SUBSEP m
  k = ++np[key]; pn[key, k] = n; pe[key, k] = e; po[key, k] = $8
  one[key, k] = (f == "fig2" || f == "fig3") && r == "interior" && n - 2 * ceil(S * h - 1e-9) <= 1
}
END {
  # a point of one particle inside, a thousand times below the series' next: left out, in the note
  # (the rows of a series come in increasing N)
  for (key in np) {
    kept = 0
    for (t = 1; t <= np[key]; ++t) {
      if (one[key, t] && t < np[key] && pe[key, t] < 1e-3 * pe[key, t + 1]) {
        split(key, kp, SUBSEP)
        note = join(note, sprintf("%s inside, %s at N = %d: its one particle inside is the middle one%s (error %.2g)", \
          kp[1] == "fig2" ? "Fig. 2" : "Fig. 3", short(kp[3]), pn[key, t], sym, pe[key, t]))
        continue
      }
      ++kept; pn[key, kept] = pn[key, t]; pe[key, kept] = pe[key, t]; po[key, kept] = po[key, t]
    }
    np[key] = kept
  }
  nf = 0
  for (i = 1; i <= nrow; ++i) if (present[lf[fig[i]]] || present[rf[fig[i]]]) row[++nf] = fig[i]
  blocks = 0; nk = 0; data = ""
  for (i = 1; i <= nf; ++i) {
    g = row[i]; opens = ""; lo = ""; hi = ""; n0 = ""; n1 = ""
    for (side = 1; side <= 2; ++side) {
      f = side == 1 ? lf[g] : rf[g]; r = side == 1 ? lr[g] : rr[g]; p = 2 * (i - 1) + side
      PF[p] = f; PR[p] = r; PB[p] = blocks; drawn = ""; c1 = c2 = c3 = 0
      nm = split(mlist[f], ms, " ")
      for (j = 1; j <= nm; ++j) {
        m = ms[j]; key = f SUBSEP r SUBSEP m
        if (!np[key]) continue
        # equal to a series drawn before it, at every N?
        nd = split(drawn, ds, " "); same = ""
        for (d = 1; d <= nd && same == ""; ++d) {
          k2 = f SUBSEP r SUBSEP ds[d]
          if (np[k2] != np[key]) continue
          eq = 1; near = 1
          for (t = 1; t <= np[key]; ++t) {
            if (pn[k2, t] != pn[key, t]) { eq = 0; near = 0; break }
            a = pe[key, t]; b = pe[k2, t]
            if ((a > b ? a - b : b - a) > 1e-6 * (a > b ? a : b)) eq = 0
            if (a > 1.5 * b || b > 1.5 * a) near = 0
          }
          if (eq) same = ds[d]
          else if (near && np[key] >= 2) opens = has(opens, m) ? opens : add(opens, m)
        }
        if (same != "") { cover[i, side, m] = same; continue }
        drawn = add(drawn, m); blocks++
        for (t = 1; t <= np[key]; ++t) {
          data = data pn[key, t] "," pe[key, t] "\n"
          e = pe[key, t]; n = pn[key, t]
          if (lo == "" || e < lo) lo = e; if (hi == "" || e > hi) hi = e
          if (n0 == "" || n < n0) n0 = n; if (n1 == "" || n > n1) n1 = n
          if (!(p in an) || n < an[p] || n == an[p] && e > ae[p]) { an[p] = n; ae[p] = e }
        }
        data = data "\n\n"
        o = po[key, np[key]] + 0  # the order at the finest level
        pr = int(o + 0.5)
        if (o == o && pr >= 1 && pr <= 3 && (o - pr < 0.3 && pr - o < 0.3)) cnt[p, pr]++
      }
      PM[p] = drawn
      # the guides: the commonest orders first, as many as leave six lines at most
      room = 6 - split(drawn, ds, " "); gl = ""
      for (taken = 0; taken < room; ++taken) {
        best = 0
        for (pr = 1; pr <= 3; ++pr) if (cnt[p, pr] > 0 && !has(gl, pr) && (best == 0 || cnt[p, pr] > cnt[p, best])) best = pr
        if (best == 0) break
        gl = add(gl, best)
      }
      PG[p] = gl
    }
    RLO[i] = lo; RHI[i] = hi; RN0[i] = n0; RN1[i] = n1; RO[i] = opens
    # the row's smoothing lengths: the study's (or the scene's own) and those built at their own
    hm = ""; h2 = ""; extra = ""
    for (side = 1; side <= 2; ++side) {
      f = side == 1 ? lf[g] : rf[g]
      nm = split(mlist[f], ms, " ")
      for (j = 1; j <= nm; ++j) {
        m = ms[j]
        if (m ~ /^riemann/) { if (!has(extra, "riemann")) extra = add(extra, "riemann") }
        else if (m == "fd") { if (!has(extra, "fd")) extra = add(extra, "fd") }
        else if (m ~ /^sbp2/) h2 = hh[f, m]
        else if (hm == "") hm = hh[f, m]
      }
    }
    words = ""
    if (h2 != "" && h2 != hm) words = "SBP2: " h2 " Δx"
    if (has(extra, "riemann")) words = (words == "" ? "" : words "; ") "the Riemann flux: no h"
    if (has(extra, "fd")) words = (words == "" ? "" : words "; ") "three-point differences: no h"
    RH[i] = (hm == "" ? "" : "h = " hm " Δx") (words == "" ? "" : (hm == "" ? words : " (" words ")"))
    # the row's legend: its methods, left panel's first, with what lies on what; then the guides
    KS[i] = nk; seen = ""
    for (side = 1; side <= 2; ++side) {
      f = side == 1 ? lf[g] : rf[g]; r = side == 1 ? lr[g] : rr[g]
      nm = split(mlist[f], ms, " ")
      for (j = 1; j <= nm; ++j) {
        m = ms[j]
        if (has(seen, m) || has(out, m) || !np[f SUBSEP r SUBSEP m]) continue
        seen = add(seen, m)
        cl = cover[i, 1, m]; cr = cover[i, 2, m]
        inl = np[lf[g] SUBSEP lr[g] SUBSEP m] > 0; inr = np[rf[g] SUBSEP rr[g] SUBSEP m] > 0
        # covered wherever it is: no entry of its own, the entry of the one it lies on says so
        if ((!inl || cl != "") && (!inr || cr != "") && (cl == cr || !inl || !inr)) {
          by = cl != "" ? cl : cr; also[i, by] = (also[i, by] == "" ? "" : also[i, by] ", ") name(m)
          continue
        }
        KM[++nk] = m
        KT[nk] = cl != "" && inl ? " (left: = " name(cl) ")" : cr != "" && inr ? " (right: = " name(cr) ")" : ""
      }
    }
    for (j = KS[i] + 1; j <= nk; ++j) if (also[i, KM[j]] != "") KT[j] = KT[j] " (" also[i, KM[j]] ": the same)"
    gl = PG[2 * i - 1]; gr = PG[2 * i]
    for (pr = 1; pr <= 3; ++pr) {
      if (!has(gl, pr) && !has(gr, pr)) continue
      KM[++nk] = "order " pr; KT[nk] = has(gl, pr) && has(gr, pr) ? "" : has(gl, pr) ? " (left)" : " (right)"
    }
    KN[i] = nk - KS[i]
  }
  no = split(out, outs, " "); left = ""
  for (j = 1; j <= no; ++j) if ((m = outs[j]) in outnamed)
    left = (left == "" ? "" : left ", ") name(m) " (" (outf[m] ~ /^fig4/ ? "Fig. 4" : outf[m] ~ /^fig5/ ? "Fig. 5" : outf[m] == "fig2" ? "Fig. 2" : "Fig. 3") ")"
  note = (note == "" ? "" : "Not drawn: " note ".") (left == "" ? "" : (note == "" ? "" : " ") "Left to the program's table: " left ".")
  printf "$CONV << EOD\n%sEOD\n", data
  printf "NF = %d\n", nf
  printf "array RF[%d]; array RH[%d]; array RLO[%d]; array RHI[%d]; array RN0[%d]; array RN1[%d]; array RO[%d]; array KN[%d]; array KS[%d]\n", \
    nf, nf, nf, nf, nf, nf, nf, nf, nf
  printf "array PF[%d]; array PR[%d]; array PM[%d]; array PG[%d]; array PB[%d]; array PN0[%d]; array PE0[%d]\n", \
    2 * nf, 2 * nf, 2 * nf, 2 * nf, 2 * nf, 2 * nf, 2 * nf
  kk = nk > 0 ? nk : 1
  printf "array KM[%d]; array KT[%d]\n", kk, kk
  for (i = 1; i <= nf; ++i) {
    printf "RF[%d] = %s; RH[%d] = %s; RLO[%d] = %.17g; RHI[%d] = %.17g; RN0[%d] = %d; RN1[%d] = %d; RO[%d] = %s; KN[%d] = %d; KS[%d] = %d\n", \
      i, q(row[i]), i, q(RH[i]), i, RLO[i] + 0, i, RHI[i] + 0, i, RN0[i], i, RN1[i], i, q(RO[i]), i, KN[i], i, KS[i]
    for (side = 1; side <= 2; ++side) {
      p = 2 * (i - 1) + side
      printf "PF[%d] = %s; PR[%d] = %s; PM[%d] = %s; PG[%d] = %s; PB[%d] = %d; PN0[%d] = %d; PE0[%d] = %.17g\n", \
        p, q(PF[p]), p, q(PR[p]), p, q(PM[p]), p, q(PG[p]), p, PB[p], p, an[p], p, ae[p] + 0
    }
  }
  for (j = 1; j <= nk; ++j) printf "KM[%d] = %s; KT[%d] = %s\n", j, q(KM[j]), j, q(KT[j])
  printf "NOTE = %s\n", q(note == "" ? "" : note)
}
