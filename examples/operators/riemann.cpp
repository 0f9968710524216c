// riemann.cpp — riemann::Acoustic's one pass over the bar (riemann.hpp explains the scheme): the
// limiters, the tiles, each tile's characteristic variables, cells, ends and update.
#include "riemann.hpp"

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <stdexcept>

#include "examples/support/fast.hpp"

namespace riemann {

namespace {

constexpr std::size_t most_steps = Acoustic::most_steps;

// The limiters, as compile-time choices (the per-particle loop below is instantiated for each),
// written with min and max only, which the vector units do in one instruction each:
//   minmod(a, b) = max(0, min(a, b)) + min(0, max(a, b)) (the smaller in size when the signs
//   agree, else 0), and minmod of three likewise.
inline double minmod(double a, double b) { return std::max(0.0, std::min(a, b)) + std::min(0.0, std::max(a, b)); }
inline double minmod(double a, double b, double c) {
  return std::max(0.0, std::min(a, std::min(b, c))) + std::min(0.0, std::max(a, std::max(b, c)));
}
template <Limiter L>
inline double slope(double sm, double sp, double central) {
  if constexpr (L == Limiter::minmod) return minmod(sm, sp);
  if constexpr (L == Limiter::vanleer) return sm * sp > 0 ? 2 * sm * sp / (sm + sp) : 0.0;
  if constexpr (L == Limiter::mc) return minmod(central, 2 * sm, 2 * sp);
  if constexpr (L == Limiter::superbee)  // the larger in size of minmod(2s⁻, s⁺) and minmod(s⁻, 2s⁺)
    return std::max(0.0, std::max(std::min(2 * sm, sp), std::min(sm, 2 * sp))) +
           std::min(0.0, std::min(std::max(2 * sm, sp), std::max(sm, 2 * sp)));
  return 0.0;  // none
}

// The step's tally, in W lanes of a fixed-width inner loop, so that the loop vectorizes (a
// single running sum is a chain the compiler may not reorder): the energy change and max |σ|,
// the latter as magnitude bits (fast.hpp: an integer max keeps a nan and vectorizes).
constexpr std::size_t W = 8;
struct Lanes {
  double e[W] = {};
  std::uint64_t m[W] = {};
  Acoustic::Tally tally(double scale) const {
    double de = 0;
    std::uint64_t big = 0;
    for (std::size_t l = 0; l < W; ++l) {
      de += e[l];
      big = std::max(big, m[l]);
    }
    return {scale * de, fast::from_magnitude_bits(big)};
  }
};
// What a pass reads and writes. step: v, σ advanced by dt into out_v, out_s, which are v and σ
// themselves (tally filled); rates (dt = 0): the rates into out_v, out_s.
struct Job {
  double p0, dt;  // p at the half step (the rates: at t), the step
  const double *v, *sigma;
  double *out_v, *out_s;
  Acoustic::Tally* tally;
  const Job* then = nullptr;         // several steps (see steps): the next
  Acoustic::Watch* watch = nullptr;  // several steps: σ to read between them
};
// What a pass hands from one tile to the next: the carry, the power at x = 0 (from tile 0)
// and the tally's lanes; and the tile's scratch arrays.
constexpr std::size_t T = 512;  // particles a tile
struct Sweep {
  double *A, *B, *FA, *FB;  // the tile's arrays, shared by every step's sweep
  double carry[4] = {0, 0, 0, 0}, power = 0;
  Lanes lanes;
};

// The loops of a tile that read several arrays and write others, as functions of their own:
// restrict on parameters (unlike on local pointers) tells the compiler the arrays do not
// overlap, so it vectorizes them without run-time overlap tests (it allows ten).
// The cells k = 0 … n − 1 (A, B at k, k + 1, k + 2; rl, rr the shares of the faces left and
// right, ih = 1/H; shift = c·Δt, 0 for the rates). The limiters scale with their arguments
// (slope(λs⁻, λs⁺, λs) = λ slope(s⁻, s⁺, s) for λ > 0), so each cell limits its half-increments
// instead of its slopes, s·H/2: the distance between two centres is (H_{J−1} + H_J)/2, so
// s⁻ H_J/2 = (q_J − q_{J−1}) r_J with r_J = H_J/(H_{J−1} + H_J), the share of that face, and
// s⁺ H_J/2 = (q_{J+1} − q_J)(1 − r_{J+1}); the central slope is their mean (a first-order
// accurate slope is all a second-order reconstruction needs). The value a face reads half a
// step upstream, c·Δt/2 short of it, is then q ± (s H/2)(1 − ν), ν = c·Δt/H: two numbers a
// particle (r, 1/H) are all the geometry a step reads.
template <Limiter L, bool prim>
FAST_INLINE void cells(std::size_t n, const double* __restrict A, const double* __restrict B,
                       const double* __restrict rl, const double* __restrict rr, const double* __restrict ih,
                       double shift, double* __restrict FA, double* __restrict FB) {
  for (std::size_t k = 0; k < n; ++k) {
    const double left = rl[k], right = 1 - rr[k];
    const double am = (A[k + 1] - A[k]) * left, ap = (A[k + 2] - A[k + 1]) * right;
    const double bm = (B[k + 1] - B[k]) * left, bp = (B[k + 2] - B[k + 1]) * right;
    const double f = 1 - shift * ih[k];  // (1 − ν)
    const double da = slope<L>(am, ap, (am + ap) * 0.5) * f, db = slope<L>(bm, bp, (bm + bp) * 0.5) * f;
    if (prim) {
      FA[k] = (A[k + 1] + da) - (B[k + 1] + db);
      FB[k] = (A[k + 1] - da) + (B[k + 1] - db);
    } else {
      FA[k] = A[k + 1] + da;
      FB[k] = B[k + 1] - db;
    }
  }
}

// Each particle q = 0 … n − 1 (α at q, q + 1; β at q + 1, q + 2) advanced in place, with
// k = ν_I: a gains k·da, b gains k·db. Its energy ½ H (ρv² + σ²/E) = H (a² + b²)/(4E) changes by
// H·k·da (2a + k·da)/(4E) + the same in b, and H·k = c·Δt: lanes.e sums da(2a + k·da) +
// db(2b + k·db), which the tally scales by c·Δt/(4E).
FAST_INLINE void advance(std::size_t n, double* __restrict s, double* __restrict v, const double* __restrict FA,
                         const double* __restrict FB, const double* __restrict ih, double cdt, double Z, Lanes& lanes) {
  const double half_over_Z = 0.5 / Z;
  const auto one = [&](std::size_t q, double& e, std::uint64_t& m) FAST_LAMBDA {
    const double k = cdt * ih[q], da = FA[q] - FA[q + 1], db = FB[q + 2] - FB[q + 1];
    const double a = s[q] - Z * v[q], b = s[q] + Z * v[q];
    e += da * (2 * a + k * da) + db * (2 * b + k * db);
    s[q] += k * ((da + db) * 0.5);
    v[q] += k * ((db - da) * half_over_Z);
    m = std::max(m, fast::magnitude_bits(s[q]));
  };
  std::size_t q = 0;
  for (; q + W <= n; q += W)
    for (std::size_t l = 0; l < W; ++l) one(q + l, lanes.e[l], lanes.m[l]);
  for (; q < n; ++q) one(q, lanes.e[0], lanes.m[0]);
}
// The rates of each particle q = 0 … n − 1.
FAST_INLINE void rates_of(std::size_t n, const double* __restrict FA, const double* __restrict FB,
                          const double* __restrict ih, double cdt, double half_over_Z, double* __restrict out_s,
                          double* __restrict out_v) {
  for (std::size_t q = 0; q < n; ++q) {
    const double k = cdt * ih[q], da = FA[q] - FA[q + 1], db = FB[q + 2] - FB[q + 1];
    out_s[q] = k * ((da + db) * 0.5);
    out_v[q] = k * ((db - da) * half_over_Z);
  }
}

}  // namespace

// One step (or the rates), in tiles of T particles so that the work stays in the cache and each
// loop runs over contiguous arrays with no dependence from one particle to the next (the
// compiler vectorizes them). In place: a tile overwrites its particles only after reading them,
// and hands the next tile the two old values it needs from before its start (carry). The state
// is then read and written once a step, 32 bytes a particle.
// Several steps (j.then, see steps): a tile's step k needs the values of step k − 1 on the
// tile and two beyond each side, so step k runs k tiles behind the first, while those tiles
// are still in the cache, each step with a carry of its own: the state crosses the memory bus
// once for all of them. Each tile does exactly the arithmetic of a single step, in the same
// order: the same bits as that many calls of step.
// Unlike fast.hpp's march, the pass has no 256-bit twin for large bars: it is bound by its
// arithmetic (the limiters), which 512-bit vectors do in half the instructions, and with
// several steps a sweep it moves a fraction of the march's bytes (docs/findings-record.md, finding 9).
// prim: the slopes of σ and Zv instead of a and b (the comparison of the banner).
template <Limiter L, bool prim, bool step>
struct Pass {
  const Acoustic& S;

  double run(const Job& j) const {  // returns −σ*_0 v*_0
    const std::size_t N = S.x.size(), last = (N - 1) / T * T;  // the last tile's start
    thread_local Vec ta, tb, fa, fb;  // a tile's a, b and α, β (see tile)
    ta.resize(T + 4);
    tb.resize(T + 4);
    fa.resize(T + 2);
    fb.resize(T + 2);
    const Job* jobs[most_steps] = {&j};
    std::size_t K = 1;
    for (; jobs[K - 1]->then && K < most_steps; ++K) jobs[K] = jobs[K - 1]->then;
    Sweep sweeps[most_steps];
    for (Sweep& w : sweeps) w = {ta.data(), tb.data(), fa.data(), fb.data(), {0, 0, 0, 0}, 0, {}};
    for (std::size_t front = 0; front <= last + (K - 1) * T; front += T)
      for (std::size_t k = 0; k < K; ++k) {  // step k on the tile k tiles behind the front
        if (front < k * T || front - k * T > last) continue;
        const std::size_t I0 = front - k * T;
        tile(*jobs[k], I0, sweeps[k]);
        if (k + 1 < K)  // σ at the level after step k, where watched
          for (std::size_t w = 0; w < j.watch->count; ++w)
            if (const std::size_t I = j.watch->at[w]; I >= I0 && I < I0 + T) j.watch->sigma[k][w] = j.out_s[I];
      }
    for (std::size_t k = 0; k < K; ++k)
      if (jobs[k]->tally) {
        *jobs[k]->tally = sweeps[k].lanes.tally(S.c * jobs[k]->dt / (4 * S.E));
        jobs[k]->tally->power = sweeps[k].power;
      }
    return sweeps[0].power;
  }

  // The tile of particles I0 … I0 + n − 1: the characteristic variables a, b of the tile and two
  // beyond each side; then, for each cell J, the a its right face receives, α_J = a_J + s_J (H_J/2 − c·Δt/2),
  // and the b its left face receives, β_J = b_J − s_J (H_J/2 − c·Δt/2), s_J the limited slopes;
  // then each particle's change. The end cells get slope 0 from zero-padded geometry (an inverse
  // gap of 0 beyond the ends makes both one-sided slopes 0, so every limiter returns 0), with no
  // branch per particle. Each face's exact Riemann solution takes α from its left and β from its
  // right: σ* = (α + β)/2, v* = (β − α)/(2Z); in conservation form H_I v̇_I = (σ*_{I+½} − σ*_{I−½})/ρ
  // and H_I σ̇_I = E (v*_{I+½} − v*_{I−½}), which is, with ν_I = c·Δt/H_I,
  //   a_I gains −ν_I (α_I − α_{I−1}),   b_I gains ν_I (β_{I+1} − β_I)
  // (σ = (a + b)/2, v = (b − a)/(2Z)). The ends: σ* = p at x = 0, so the a entering there is
  // 2p − β_1; v* = 0 at x = L, so the b entering there is α_N.
  FAST_INLINE void tile(const Job& j, std::size_t I0, Sweep& w) const {
    const std::size_t N = S.x.size(), n = std::min(N, I0 + T) - I0;
    const double cdt = step ? S.c * j.dt : S.c;  // ν_I = cdt / H_I (the rates: Δt = 1)
    const double* ih = &S.inv_H[I0];
    characteristics(j, I0, n, w);
    // α, β at J = I0 − 1 … I0 + n (local k = J − I0 + 1)
    cells<L, prim>(n + 2, w.A, w.B, &S.share_pad[I0], &S.share_pad[I0 + 1], ih, step ? cdt : 0, w.FA, w.FB);
    if (I0 == 0) left_end(j.p0, cdt * ih[1], w);
    // Cell N is local k = N − I0, in this tile's cells (k ≤ n + 1) in the last tile and, when the
    // last tile holds cell N alone, in the one before, whose last particle reads that cell's β too.
    if (const std::size_t kN = N - I0; kN <= n + 1) right_end(kN, n, cdt * ih[kN], w);
    if (step) {  // (the lanes copied to a local: the compiler then knows no store to σ or v changes them)
      Lanes lanes = w.lanes;
      advance(n, j.out_s + I0, j.out_v + I0, w.FA, w.FB, ih + 1, cdt, S.Z, lanes);
      w.lanes = lanes;
    } else {
      rates_of(n, w.FA, w.FB, ih + 1, cdt, 0.5 / S.Z, j.out_s + I0, j.out_v + I0);
    }
  }

  // a, b at J = I0 − 2 … I0 + n + 1 (local m = J − I0 + 2) into w.A, w.B, zero outside the bar:
  // the entries inside in one contiguous loop, those before (carried, or beyond the end) and
  // those beyond the other end set apart; the last two kept in the carry for the next tile
  FAST_INLINE void characteristics(const Job& j, std::size_t I0, std::size_t n, Sweep& w) const {
    const std::size_t N = S.x.size();
    double* carry = w.carry;
    double* __restrict A = w.A;
    double* __restrict B = w.B;
    std::size_t m0 = I0 >= 2 ? 0 : 2 - I0;
    const std::size_t m1 = std::min(n + 4, N + 2 - I0);  // J in [0, N)
    for (std::size_t m = 0; m < m0; ++m) A[m] = B[m] = 0;
    if (step && I0 > 0) {
      A[0] = carry[0];
      A[1] = carry[1];
      B[0] = carry[2];
      B[1] = carry[3];
      m0 = 2;
    }
    for (std::size_t m = m1; m < n + 4; ++m) A[m] = B[m] = 0;
    const double* sg = j.sigma + (I0 + m0 - 2);
    const double* vv = j.v + (I0 + m0 - 2);
    for (std::size_t m = 0; m < m1 - m0; ++m) {
      const double sj = sg[m], zv = S.Z * vv[m];
      A[m0 + m] = prim ? sj : sj - zv;
      B[m0 + m] = prim ? zv : sj + zv;
    }
    // J = I0 + n − 2, I0 + n − 1
    carry[0] = A[n];
    carry[1] = A[n + 1];
    carry[2] = B[n];
    carry[3] = B[n + 1];
  }
  // the characteristic variables of cell m (A, B hold σ and Zv when prim)
  static double a_of(const Sweep& w, std::size_t m) { return prim ? w.A[m] - w.B[m] : w.A[m]; }
  static double b_of(const Sweep& w, std::size_t m) { return prim ? w.A[m] + w.B[m] : w.B[m]; }
  // x = 0: σ* = p, b from the bar; step: cell 0's outflow implicit
  FAST_INLINE void left_end(double p0, double nu0, Sweep& w) const {
    if (step) w.FB[1] = (b_of(w, 2) + nu0 * w.FB[2]) / (1 + nu0);
    w.FA[0] = 2 * p0 - w.FB[1];
    if (step) w.FA[1] = (a_of(w, 2) + nu0 * w.FA[0]) / (1 + nu0);
    w.power = -p0 * (w.FB[1] - p0) / S.Z;  // v* = (β_1 − p)/Z
  }
  // x = L: v* = 0, a from the bar; step: cell N's outflow implicit (cell N at local kN)
  FAST_INLINE void right_end(std::size_t kN, std::size_t n, double nuN, Sweep& w) const {
    const double aN = step ? (a_of(w, kN + 1) + nuN * w.FA[kN - 1]) / (1 + nuN) : w.FA[kN];
    if (step) {
      w.FA[kN] = aN;
      w.FB[kN] = (b_of(w, kN + 1) + nuN * aN) / (1 + nuN);
    }
    if (kN == n) w.FB[n + 1] = aN;  // the b entering at x = L
  }
};

namespace {

// The pass for this limiter and these variables; returns −σ*_0 v*_0.
template <bool prim, bool step>
double by_limiter(const Acoustic& S, const Job& j) {
  switch (S.limiter) {
    case Limiter::minmod: return Pass<Limiter::minmod, prim, step>{S}.run(j);
    case Limiter::vanleer: return Pass<Limiter::vanleer, prim, step>{S}.run(j);
    case Limiter::mc: return Pass<Limiter::mc, prim, step>{S}.run(j);
    case Limiter::superbee: return Pass<Limiter::superbee, prim, step>{S}.run(j);
    case Limiter::none: break;
  }
  return Pass<Limiter::none, prim, step>{S}.run(j);
}
template <bool step>
double dispatch(const Acoustic& S, const Job& j) {
  return S.primitive ? by_limiter<true, step>(S, j) : by_limiter<false, step>(S, j);
}

}  // namespace

Acoustic::Acoustic(const Vec& positions, double rho_, double E_, Limiter L, std::function<double(double)> p_)
    : x(positions), H(sph::Particles(positions, 1).dx), rho(rho_), E(E_), Z(std::sqrt(rho_ * E_)),
      c(std::sqrt(E_ / rho_)), limiter(L), p(std::move(p_)) {
  const std::size_t N = x.size();
  if (N < 3) throw std::invalid_argument("riemann: needs at least 3 particles");
  // The geometry a pass reads, once, padded beyond the ends (see Pass and cells): each face's
  // share r_J = H_J/(H_{J−1} + H_J) for the slopes, and 1/H for ν_J = c·Δt/H_J.
  centre.resize(N);
  for (std::size_t J = 0; J < N; ++J) {  // the cell of J: from the midpoint before it to the one after
    const double left = J == 0 ? x[0] : (x[J - 1] + x[J]) / 2, right = J + 1 == N ? x[N - 1] : (x[J] + x[J + 1]) / 2;
    centre[J] = (left + right) / 2;
  }
  share_pad.assign(N + 4, 1);
  inv_H.assign(N + 4, 0);
  share_pad[0] = share_pad[1] = 0;
  for (std::size_t J = 1; J < N; ++J) share_pad[J + 1] = H[J] / (H[J - 1] + H[J]);
  for (std::size_t J = 0; J < N; ++J) inv_H[J + 1] = 1 / H[J];
}

void Acoustic::rates(double t, const Vec& v, const Vec& sigma, Vec& v_dot, Vec& sigma_dot, double* power) const {
  v_dot.resize(x.size());
  sigma_dot.resize(x.size());
  const double P = dispatch<false>(*this, {p(t), 0.0, v.data(), sigma.data(), v_dot.data(), sigma_dot.data(), nullptr});
  if (power) *power = P;
}

void Acoustic::step(double t, double dt, Vec& v, Vec& sigma, double* work, Tally* tally) const {
  Tally T;
  const double P = dispatch<true>(*this, {p(t + dt / 2), dt, v.data(), sigma.data(), v.data(), sigma.data(), &T});
  if (work) *work += dt * P;
  if (tally) *tally = T;
}

void Acoustic::steps(const double t[], double dt, std::size_t K, Vec& v, Vec& sigma, double work[], Tally tally[],
                     Watch& between) const {
  if (K == 0 || K > most_steps) throw std::invalid_argument("riemann: steps takes 1 to 4 steps a sweep");
  if (between.count > 3) throw std::invalid_argument("riemann: steps watches at most 3 particles");
  Job jobs[most_steps];
  for (std::size_t k = K; k-- > 0;)  // each job hands on to the next
    jobs[k] = {p(t[k] + dt / 2), dt, v.data(), sigma.data(), v.data(), sigma.data(), &tally[k],
               k + 1 < K ? &jobs[k + 1] : nullptr, &between};
  dispatch<true>(*this, jobs[0]);
  for (std::size_t k = 0; k < K; ++k) work[k] += dt * tally[k].power;
}

}  // namespace riemann
