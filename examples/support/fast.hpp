// fast.hpp — the speed layer of the scenes' march; the core (sph.hpp) does not need it.
//
// An sph::Operator stores every row's coefficients, so a step streams them all from memory:
// at 10⁶ particles that, not the arithmetic, is the cost. On a uniform layout the interior
// rows are one stencil shifted (up to the rounding of the positions), so fast::Operator keeps
// the longest such run of rows once, as a loop with a width fixed at compile time (and, for an
// antisymmetric stencil, half the multiplications), and the other rows (the ends, or every row
// of an irregular layout) as they were, in loops of fixed width too. Its result differs from
// the sph::Operator's by round-off; tests/test_fast.cpp checks both properties.
#pragma once
#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <vector>

#include "sph.hpp"

// The vector width, chosen by size. With AVX-512, g++ uses 512-bit vectors; on this project's
// machine they are the faster while the state fits in its caches and 1.4 to 3 times slower once
// it does not (a 512-bit load that is not aligned to 64 bytes always spans two cache lines, and
// a stencil's loads cannot all be aligned). So the march of a large bar is compiled a second
// time with vectors of at most 256 bits and runs that way from narrow_from particles on: the
// crossover measured here (docs/speed.md: make bench times this build and one with 512-bit
// vectors at every size, from 10⁴ to 10⁷). The results are the same bits either way (the same
// operations in the same order). Other compilers, or machines without the attribute, get one version.
// (-DFAST_WIDE_ONLY builds the one version everywhere: make bench's comparison.)
#if defined(__GNUC__) && !defined(__clang__) && (defined(__x86_64__) || defined(__i386__)) && !defined(FAST_WIDE_ONLY)
#define FAST_NARROW_VECTORS __attribute__((target("prefer-vector-width=256"), noinline))  // (inlined, it would take its caller's options)
#define FAST_INLINE __attribute__((always_inline)) inline  // into both versions, each vectorized with its options
#define FAST_LAMBDA __attribute__((always_inline))  // a lambda inlined the same way
#define FAST_HAS_NARROW 1
#else
#define FAST_NARROW_VECTORS
#define FAST_INLINE inline
#define FAST_LAMBDA
#define FAST_HAS_NARROW 0
#endif

namespace fast {

using sph::Vec;
constexpr std::size_t narrow_from = 500000;  // particles: a state of 8 MB and more

// max |v| over a loop, kept as an integer so that the loop vectorizes. A non-negative double's
// bit pattern orders like the number (IEEE 754), and |nan|'s lies above |inf|'s, so the largest
// pattern with the sign cleared is max |v| when every v is finite, and a nan's otherwise. A max
// over doubles, or the old test "finite += v − v", is a floating-point reduction that the
// compiler may not reorder (a nan, or the order of a sum, could change its result), so it
// keeps the whole loop scalar; an integer max has no such freedom to lose (docs/speed.md).
inline std::uint64_t magnitude_bits(double v) {
  std::uint64_t b;
  std::memcpy(&b, &v, sizeof b);
  return b & 0x7fffffffffffffffULL;  // the sign cleared: |v|
}
inline double from_magnitude_bits(std::uint64_t b) {  // max |v| back, nan when one was not finite
  double v;
  std::memcpy(&v, &b, sizeof v);
  return std::isfinite(v) ? v : NAN;
}

class Operator {
 public:
  Operator() = default;
  // Keeps D's longest run of equal rows as one stencil, the others as a band and a rest
  // (fast.cpp, with apply_add: compiled once, not in every program).
  explicit Operator(const sph::Operator& D);
  std::size_t rows() const { return n_; }
  // rows kept in memory: the shared stencil once, the band's rows and the rest
  std::size_t stored_rows() const { return rest_rows() + band_rows() + (run_last_ > run_first_); }
  std::size_t band_rows() const { return band_last_ - band_first_; }
  std::size_t rest_rows() const { return row_.size(); }  // the rows neither shared nor in the band

  // out += a·(D u + bL gL + bR gR), like sph::Operator::apply_add.
  void apply_add(const Vec& u, Vec& out, double a, double gL = 0, double gR = 0) const;
  // The same, returning max_I |out_I| as it wrote them (nan when one is not finite), so that a
  // march's growth check needs no pass of its own.
  double apply_add_max(const Vec& u, Vec& out, double a, double gL = 0, double gR = 0) const;

 private:
  std::size_t n_ = 0, width_ = 0;
  std::size_t run_first_ = 0, run_last_ = 0;  // rows [run_first, run_last) share stencil_
  long offset_ = 0;                           // their window starts at column I + offset
  bool odd_ = false;                          // the stencil is antisymmetric
  Vec stencil_;
  std::size_t band_first_ = 0, band_last_ = 0, band_width_ = 0, band_offset_ = 0;  // rows [band_first, band_last)
  Vec band_;                                  // read u from I − band_offset, coefficients by column
  std::vector<std::size_t> row_, first_;      // the rest: row index, first column,
  Vec c_;                                     // and coefficients
  Vec bL_, bR_;

  static double join(double a, double b) { return a == a && b == b ? std::max(a, b) : NAN; }  // max, nan kept

  // The constructor's phases (fast.cpp).
  bool centre(const sph::Operator& D, std::size_t I, double tolerance, Vec& out) const;  // row I, centred
  void find_run(const sph::Operator& D, double tolerance);
  void choose_band(const sph::Operator& D);
  void keep_stencil(const sph::Operator& D, double tolerance);
  void keep_band_and_rest(const sph::Operator& D);

  // add() compiled again with vectors of at most 256 bits (the banner): the loops are inlined
  // into it and vectorized with its options.
  template <bool track>
  FAST_NARROW_VECTORS double add_narrow(const Vec& u, Vec& out, double a, double gL, double gR) const {
    return add<track>(u, out, a, gL, gR);
  }

  template <bool track>
  FAST_INLINE double add(const Vec& u, Vec& out, double a, double gL, double gR) const {
    // The boundary data first, so that the loops below see each row's final value when they
    // track max |out|.
    for (std::size_t I = 0; I < bL_.size(); ++I) out[I] += a * bL_[I] * gL;
    for (std::size_t k = 0; k < bR_.size(); ++k) out[n_ - 1 - k] += a * bR_[k] * gR;
    double big;
    switch (width_ * 2 + odd_) {  // h/Δx from 1 to 2.5 (sbp2's) gives widths 3 to 11 (2: 9)
      case 7: big = run<3, true, track>(u, out, a); break;
      case 11: big = run<5, true, track>(u, out, a); break;
      case 15: big = run<7, true, track>(u, out, a); break;
      case 19: big = run<9, true, track>(u, out, a); break;
      case 23: big = run<11, true, track>(u, out, a); break;
      case 6: big = run<3, false, track>(u, out, a); break;
      case 10: big = run<5, false, track>(u, out, a); break;
      case 14: big = run<7, false, track>(u, out, a); break;
      case 18: big = run<9, false, track>(u, out, a); break;
      case 22: big = run<11, false, track>(u, out, a); break;
      default: big = run<0, false, track>(u, out, a);
    }
    std::uint64_t in_band = 0;
    switch (band_width_) {
      case 3: in_band = band<3, track>(u, out, a); break;
      case 5: in_band = band<5, track>(u, out, a); break;
      case 7: in_band = band<7, track>(u, out, a); break;
      case 9: in_band = band<9, track>(u, out, a); break;
      case 11: in_band = band<11, track>(u, out, a); break;
      case 13: in_band = band<13, track>(u, out, a); break;
      case 15: in_band = band<15, track>(u, out, a); break;
      default: break;  // no band
    }
    double rest;
    switch (width_) {  // the rest, with the width fixed at compile time where it is common
      case 3: rest = rows<3, track>(u, out, a); break;
      case 5: rest = rows<5, track>(u, out, a); break;
      case 7: rest = rows<7, track>(u, out, a); break;
      default: rest = rows<0, track>(u, out, a);
    }
    // (std::max would drop a nan in its second argument)
    return track ? join(join(big, rest), from_magnitude_bits(in_band)) : 0;
  }

  // The band's rows, out_I += a Σ_k band_[k·m + I − band_first] u_{I − band_offset + k}; with
  // track, returns max |out_I| over them as magnitude_bits.
  template <std::size_t W, bool track>
  FAST_INLINE std::uint64_t band(const Vec& u, Vec& out, double a) const {
    return band_loop<W, track>(band_last_ - band_first_, band_.data(), u.data() + (band_first_ - band_offset_),
                               out.data() + band_first_, a);
  }
  // The band's loop, its arrays as restrict parameters: the compiler takes restrict on
  // parameters (not on local pointers), and without it a wide band needs more run-time overlap
  // tests than it allows (ten) and stays scalar.
  template <std::size_t W, bool track>
  static FAST_INLINE std::uint64_t band_loop(std::size_t m, const double* __restrict c, const double* __restrict uI,
                                             double* __restrict o, double a) {
    std::uint64_t big = 0;
    // hot loop: band rows (scripts/bench reports whether it vectorized)
    for (std::size_t e = 0; e < m; ++e) {
      double sum = 0;
      for (std::size_t k = 0; k < W; ++k) sum += c[k * m + e] * uI[e + k];
      const double v = o[e] + a * sum;
      o[e] = v;
      if (track) big = std::max(big, magnitude_bits(v));
    }
    return big;
  }

  // The rows kept as they are, out_I += a Σ_k c_Ik u_{first_I + k}; with track, returns max
  // |out_I| over them (nan when one is not finite), as run() does.
  template <std::size_t W, bool track>
  FAST_INLINE double rows(const Vec& u, Vec& out, double a) const {
    const std::size_t w = W ? W : width_;
    const double* c = c_.data();
    std::uint64_t big = 0;
    // loop: the rest, a few rows at the ends (indexed rows: it does not vectorize, nor need to)
    for (std::size_t e = 0; e < row_.size(); ++e, c += w) {
      const double* uI = u.data() + first_[e];
      double sum = 0;
      for (std::size_t k = 0; k < w; ++k) sum += c[k] * uI[k];
      const double v = out[row_[e]] + a * sum;
      out[row_[e]] = v;
      if (track) big = std::max(big, magnitude_bits(v));
    }
    return from_magnitude_bits(big);
  }

  // The shared stencil over its rows, scaled by a once; with track, returns max |out_I| there
  // (nan when one is not finite; kept as magnitude_bits, so the loop vectorizes).
  template <std::size_t W, bool odd, bool track>
  FAST_INLINE double run(const Vec& u, Vec& out, double a) const {
    if (run_last_ == run_first_) return 0;  // no shared stencil (an irregular layout)
    const std::size_t w = W ? W : width_;
    double s[W ? W : 1];  // the stencil times a, in registers
    if (W)
      for (std::size_t k = 0; k < W; ++k) s[k] = a * stencil_[k];
    const double* sp = W ? s : stencil_.data();
    const double scale = W ? 1 : a;
    const double* __restrict uI = u.data() + (long(run_first_) + offset_);  // u and out do not overlap
    double* __restrict o = out.data();
    std::uint64_t big = 0;
    const auto row = [&](std::size_t I, const double* ui) FAST_LAMBDA {  // out_I += a (stencil · u)
      double sum = 0;
      if (odd)
        for (std::size_t k = 0; k < w / 2; ++k) sum += sp[w - 1 - k] * (ui[w - 1 - k] - ui[k]);
      else
        for (std::size_t k = 0; k < w; ++k) sum += sp[k] * ui[k];
      const double v = o[I] + scale * sum;
      o[I] = v;
      if (track) big = std::max(big, magnitude_bits(v));
    };
    // The first few rows one by one, until the window's first load is 64-byte aligned: the
    // vector loop then reads u from aligned addresses (sbp's run starting at row 43 was 12 %
    // slower at 10⁶ than cspm's at row 2, only for that). Each row's sum is the same either way.
    const std::size_t misaligned = (reinterpret_cast<std::uintptr_t>(uI) / sizeof(double)) % 8;
    const std::size_t head = std::min(run_last_, run_first_ + (8 - misaligned) % 8);
    std::size_t I = run_first_;
    for (; I < head; ++I, ++uI) row(I, uI);
    if (W) {
      big = std::max(big, run_loop<W, odd, track>(run_last_ - I, s, uI, o + I));
      return from_magnitude_bits(big);
    }
    // loop: a stencil of another width (h/Δx beyond 2), its width not known to the compiler
    for (; I < run_last_; ++I, ++uI) row(I, uI);
    return from_magnitude_bits(big);
  }
  // The shared stencil's vector loop: the same sums in the same order as row() above (the same
  // bits), its arrays as restrict parameters as in band_loop (without them, overlap tests guard
  // the loop: the march at 10⁶ particles took 0.69 ns a particle-step, 0.54–0.59 this way; make
  // bench, cspm-march).
  template <std::size_t W, bool odd, bool track>
  static FAST_INLINE std::uint64_t run_loop(std::size_t m, const double* __restrict sp, const double* __restrict uI,
                                            double* __restrict o) {
    std::uint64_t big = 0;
    // hot loop: shared stencil (scripts/bench reports whether it vectorized)
    for (std::size_t e = 0; e < m; ++e) {
      double sum = 0;
      if (odd)
        for (std::size_t k = 0; k < W / 2; ++k) sum += sp[W - 1 - k] * (uI[e + W - 1 - k] - uI[e + k]);
      else
        for (std::size_t k = 0; k < W; ++k) sum += sp[k] * uI[e + k];
      const double v = o[e] + sum;
      o[e] = v;
      if (track) big = std::max(big, magnitude_bits(v));
    }
    return big;
  }
};

double max_abs(const Vec& u);  // max_I |u_I|, nan when one is not finite

}  // namespace fast
