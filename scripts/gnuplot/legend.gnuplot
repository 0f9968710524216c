# The page's one legend, of the entries added with key_add() (common.gnuplot), row after row and
# left to right, each row centred, a row as wide as the page allows:
#   call "scripts/gnuplot/legend.gnuplot" "rows"   sets legend_h, the height the legend needs
#                                                   (screen fraction), to lay the panels out above it
#   call "scripts/gnuplot/legend.gnuplot" B T       draws it in the strip between screen heights B
#                                                   and T, as the page's last plot (an empty frame
#                                                   carrying the entries as labels and arrows)
# Both take the legend's left and right edges (screen fractions) after these, the whole page's
# width (0 1) without them: a panel's own legend sits below that panel ("rows" L R, B T L R; a
# page of two legends adds the first's entries, draws them, sets K_n = 0 and adds the second's).
# an entry: its sample (3 characters wide), a gap, its text, and a wider gap before the next one
k_sample = 3.6 * char_w
k_width(i) = k_sample + (1 + strlen(K_text[i]) + 2.5) * char_w
array K_row[60]; array K_x[60]; array R_w[60]
rows_mode = (ARG1 eq "rows")
k_l = rows_mode ? (ARGC >= 3 ? real(ARG2) : 0.0) : (ARGC >= 4 ? real(ARG3) : 0.0)
k_r = rows_mode ? (ARGC >= 3 ? real(ARG3) : 1.0) : (ARGC >= 4 ? real(ARG4) : 1.0)
k_rows = 1; R_w[1] = 0
do for [i = 1:K_n] {
  if (R_w[k_rows] > 0 && R_w[k_rows] + k_width(i) > 0.98 * (k_r - k_l)) { k_rows = k_rows + 1; R_w[k_rows] = 0 }
  K_row[i] = k_rows; K_x[i] = R_w[k_rows]; R_w[k_rows] = R_w[k_rows] + k_width(i)
}
legend_h = (k_rows + 0.6) * line_h
if (rows_mode) { exit }
kb = real(ARG1); kt = real(ARG2)
unset label; unset arrow; unset object
do for [i = 1:K_n] {
  r = K_row[i]
  x0 = (k_l + k_r) / 2.0 - (R_w[r] - 2.5 * char_w) / 2 + K_x[i]
  y0 = (kb + kt) / 2 + ((k_rows + 1) / 2.0 - r) * line_h
  if (strstrt(K_kind[i], "l")) {
    set arrow from screen x0, screen y0 to screen x0 + k_sample, screen y0 nohead \
      lc rgb K_color[i] lw K_lw[i] dt K_dt[i] front
  }
  if (strstrt(K_kind[i], "p")) {
    set label "" at screen x0 + k_sample / 2, screen y0 point pt K_pt[i] ps K_ps[i] lc rgb K_color[i] front
  }
  set label K_text[i] at screen x0 + k_sample + char_w, screen y0 left noenhanced front
}
set lmargin at screen 0.01; set rmargin at screen 0.99; set bmargin at screen kb; set tmargin at screen kt
unset border; unset tics; unset xlabel; unset ylabel; unset x2label; unset y2label; unset title; unset grid
unset logscale; unset key; unset colorbox
set xrange [0:1]; set yrange [0:1]
plot NaN notitle
