// fast.cpp — fast::Operator's construction and its two apply functions (examples/support/fast.hpp
// explains both), compiled once: the loops' templates are instantiated here, not in every
// program that marches the bar. Every program and the tests link it.
#include "fast.hpp"

namespace fast {

Operator::Operator(const sph::Operator& D) : n_(D.rows()), width_(D.width), bL_(D.bL), bR_(D.bR) {
  // Positions a + (b − a)i/(n − 1) carry a rounding of ε·|x| against a spacing |x|/n, so the
  // rows of a uniform layout differ by a few ε·n: that much is still "the same stencil".
  const double tolerance = std::max(1e-12, 16 * 2.220446049250313e-16 * double(n_));
  find_run(D, tolerance);
  choose_band(D);
  // A short run amid rows that differ (sbp2's rows on a uniform layout agree to its solver's
  // round-off, 1e-12 and more, in stretches of a few hundred) would cut the band in two and
  // leave one part to the rest's loop, which does not vectorize (at 20 000 rows and h = 2.5Δx,
  // 1.88 ns a row against 1.48 with the band, medians of five). Then the band takes them all,
  // the run's rows too.
  const std::size_t run = run_last_ - run_first_;
  if (n_ - run - band_rows() > run) {
    run_first_ = run_last_ = 0;
    choose_band(D);
  }
  if (run_last_ > run_first_) keep_stencil(D, tolerance);
  keep_band_and_rest(D);
}

// Row I of D on the centred window I − r … I + r (r = (width − 1)/2), into out: the neighbour
// search takes a particle at exactly the support's distance in or out as the rounding of its
// position falls, so windows start at I − r or one later, with a coefficient of ~0 at the
// far end (the kernel vanishes there). A row with anything but ~0 outside, or whose window
// leaves the particles, has no centred form (false).
bool Operator::centre(const sph::Operator& D, std::size_t I, double tolerance, Vec& out) const {
  const std::size_t r = width_ / 2;
  if (width_ % 2 == 0 || I < r || I + r >= n_) return false;
  double scale = 0;
  for (std::size_t k = 0; k < width_; ++k) scale = std::max(scale, std::abs(D.c[I * width_ + k]));
  std::fill(out.begin(), out.end(), 0.0);
  for (std::size_t k = 0; k < width_; ++k) {
    const long d = long(D.first[I] + k) - long(I);  // column − row
    const double v = D.c[I * width_ + k];
    if (std::labs(d) <= long(r)) out[std::size_t(d + long(r))] = v;
    else if (std::abs(v) > tolerance * scale) return false;
  }
  return true;
}

// The longest run of rows whose centred forms agree (to the tolerance) with its first row's;
// none when it is shorter than 3.
void Operator::find_run(const sph::Operator& D, double tolerance) {
  Vec ref(width_), centred(width_);
  for (std::size_t I = 0; I < n_;) {
    std::size_t J = I + 1;
    if (centre(D, I, tolerance, ref)) {
      double scale = 0;
      for (double v : ref) scale = std::max(scale, std::abs(v));
      for (; J < n_ && centre(D, J, tolerance, centred); ++J) {
        double diff = 0;
        for (std::size_t k = 0; k < width_; ++k) diff = std::max(diff, std::abs(centred[k] - ref[k]));
        if (diff > tolerance * scale) break;
      }
    }
    if (J - I > run_last_ - run_first_) {
      run_first_ = I;
      run_last_ = J;
    }
    I = J;
  }
  if (run_last_ - run_first_ < 3) run_first_ = run_last_ = 0;
}

// The other rows, [0, run_first) and [run_last, n): every row of an irregular layout. The
// longest block of them whose windows all fit in I − L … I − L + band_width − 1 (L the largest
// reach to the left among them) is kept as a band (keep_band_and_rest says how); none under 16 rows.
void Operator::choose_band(const sph::Operator& D) {
  const auto off_run = [&](std::size_t I) { return I < run_first_ || I >= run_last_; };  // not in the shared run
  const auto fits = [&](std::size_t I) { return D.first[I] + width_ <= n_ && I + width_ < n_ && I >= width_; };
  std::size_t left = 0, right = 0;  // the largest reach to the left and right of the rows that qualify
  for (std::size_t I = 0; I < n_; ++I)
    if (off_run(I) && fits(I)) {
      left = std::max(left, I - D.first[I]);
      right = std::max(right, D.first[I] + width_ - 1 - I);
    }
  band_width_ = left + right + 1;
  for (std::size_t w : {3, 5, 7, 9, 11, 13, 15})  // padded to a width the loops are compiled for
    if (band_width_ <= w) { band_width_ = w; break; }
  band_offset_ = left;
  band_first_ = band_last_ = 0;
  for (std::size_t I = 0; I < n_;) {  // the longest block of rows whose windows fit
    std::size_t J = I;
    while (J < n_ && off_run(J) && J >= left && J - left + band_width_ <= n_ && D.first[J] + left >= J &&
           D.first[J] + width_ <= J - left + band_width_)
      ++J;
    if (J - I > band_last_ - band_first_) {
      band_first_ = I;
      band_last_ = J;
    }
    I = J + 1;
  }
  if (band_last_ - band_first_ < 16 || band_width_ > 15) band_first_ = band_last_ = 0;  // not worth it
}

// The shared stencil: the centred form of the run's first row, nearest x = 0 (its positions
// carry the least rounding). A first derivative on a uniform layout is antisymmetric about its
// centre, c_{−k} = −c_k (to the same rounding): then Σ c_k (u_{I+k} − u_{I−k}) takes half the
// multiplications (what a hand-written loop does), with c_k the mean of the two.
void Operator::keep_stencil(const sph::Operator& D, double tolerance) {
  offset_ = -long(width_ / 2);
  stencil_.assign(width_, 0.0);
  centre(D, run_first_, tolerance, stencil_);
  double scale = 0, asym = 0;
  for (std::size_t k = 0; k < width_; ++k) {
    scale = std::max(scale, std::abs(stencil_[k]));
    asym = std::max(asym, std::abs(stencil_[k] + stencil_[width_ - 1 - k]));
  }
  odd_ = asym <= tolerance * scale;
  if (odd_)
    for (std::size_t k = 0; k < width_ / 2; ++k) {
      stencil_[width_ - 1 - k] = (stencil_[width_ - 1 - k] - stencil_[k]) / 2;
      stencil_[k] = -stencil_[width_ - 1 - k];
    }
}

// The band: coefficient k of row I at band_[k·m + I − band_first] (m rows), zeros padding each
// window, so that the loop over its rows reads u, the coefficients and out at consecutive
// addresses, with the width fixed at compile time, and vectorizes. A padded zero adds nothing
// to a sum (x + 0 = x, and a sum begun at +0 is never −0), so the result is the same to the
// last bit as the row's own loop. The rest (a few rows at the ends) as they are.
void Operator::keep_band_and_rest(const sph::Operator& D) {
  const std::size_t m = band_last_ - band_first_;
  band_.assign(band_width_ * m, 0.0);
  for (std::size_t I = band_first_; I < band_last_; ++I)
    for (std::size_t k = 0; k < width_; ++k)
      band_[(D.first[I] + k - (I - band_offset_)) * m + (I - band_first_)] = D.c[I * width_ + k];
  for (std::size_t I = 0; I < n_; ++I) {
    if ((I >= run_first_ && I < run_last_) || (I >= band_first_ && I < band_last_)) continue;
    row_.push_back(I);
    first_.push_back(D.first[I]);
    c_.insert(c_.end(), D.c.begin() + long(I * width_), D.c.begin() + long((I + 1) * width_));
  }
}

void Operator::apply_add(const Vec& u, Vec& out, double a, double gL, double gR) const {
  if (FAST_HAS_NARROW && n_ >= narrow_from) add_narrow<false>(u, out, a, gL, gR);
  else add<false>(u, out, a, gL, gR);
}
double Operator::apply_add_max(const Vec& u, Vec& out, double a, double gL, double gR) const {
  return FAST_HAS_NARROW && n_ >= narrow_from ? add_narrow<true>(u, out, a, gL, gR) : add<true>(u, out, a, gL, gR);
}

double max_abs(const Vec& u) {
  std::uint64_t big = 0;
  for (double v : u) big = std::max(big, magnitude_bits(v));
  return from_magnitude_bits(big);
}

}  // namespace fast
