// sph.cpp — the formulas of sph.hpp, in the paper's order (Eq. 4, 3, 5, 6, 10, 11, 12).
#include "sph.hpp"

#include <algorithm>
#include <cmath>
#include <random>
#include <sstream>
#include <string>

namespace sph {

namespace {
const double pi = 3.14159265358979323846;

std::string num(double v) {
  std::ostringstream os;
  os.precision(17);
  os << v;
  return os.str();
}
[[noreturn]] void fail(const std::string& what) { throw std::invalid_argument("sph: " + what); }

// The bracket of Eq. 4 and its first two derivatives in s.
double f(double s) {
  if (s < 1) return 2.0 / 3.0 - s * s + 0.5 * s * s * s;
  if (s < 2) return (2 - s) * (2 - s) * (2 - s) / 6;
  return 0;
}
double f_s(double s) {
  if (s < 1) return -2 * s + 1.5 * s * s;
  if (s < 2) return -0.5 * (2 - s) * (2 - s);
  return 0;
}
double f_ss(double s) {
  if (s < 1) return -2 + 3 * s;
  if (s < 2) return 2 - s;
  return 0;
}
}  // namespace

// ---- Eq. 4 ----------------------------------------------------------------------------
double alpha_d(int d, double h) {
  if (d == 1) return 1 / h;
  if (d == 2) return 15 / (7 * pi * h * h);
  if (d == 3) return 3 / (2 * pi * h * h * h);
  fail("dimension d = " + std::to_string(d) + " is not 1, 2 or 3");
}
double w(double s, double h, int d) { return alpha_d(d, h) * f(s); }
double dw_ds(double s, double h, int d) { return alpha_d(d, h) * f_s(s); }
double d2w_ds2(double s, double h, int d) { return alpha_d(d, h) * f_ss(s); }

// Eq. 7: ∂w/∂x = (∂s/∂x)(∂w/∂s), ∂s/∂x = sign(x − x_I)/h, taken at x = x_J.
double dw_dx(double x_I, double x_J, double h) {
  const double r = x_J - x_I;
  if (r == 0) return 0;
  return (r > 0 ? 1 : -1) * dw_ds(std::abs(r) / h, h) / h;
}
// Differentiating twice brings sign(·)² = 1: the second derivative is symmetric.
double d2w_dx2(double x_I, double x_J, double h) {
  return d2w_ds2(std::abs(x_J - x_I) / h, h) / (h * h);
}

// ---- Particles and cells ----------------------------------------------------------------
Particles::Particles(Vec positions, double h_) : x(std::move(positions)), h(h_) {
  const std::size_t N = x.size();
  if (N < 2) fail("need at least two particles, got " + std::to_string(N));
  for (std::size_t J = 0; J < N; ++J) {
    if (!std::isfinite(x[J])) fail("position x[" + std::to_string(J) + "] = " + num(x[J]) + " is not finite");
    if (J > 0 && !(x[J] > x[J - 1]))
      fail("positions must be strictly increasing, but x[" + std::to_string(J) + "] = " + num(x[J]) +
           " does not exceed x[" + std::to_string(J - 1) + "] = " + num(x[J - 1]));
  }
  if (!(std::isfinite(h) && h > 0)) fail("smoothing length h = " + num(h) + " must be finite and > 0");
  // Δx_J: the average distance to the points on either side (Eq. 3); half cells at the ends.
  dx.resize(N);
  dx[0] = (x[1] - x[0]) / 2;
  dx[N - 1] = (x[N - 1] - x[N - 2]) / 2;
  for (std::size_t J = 1; J + 1 < N; ++J) dx[J] = (x[J + 1] - x[J - 1]) / 2;
}

std::pair<std::size_t, std::size_t> Particles::near(double x0) const {
  // Binary search on x0 ± 2h, then the edges settled with the kernel's own test s < 2, so that
  // rounding in x0 ± 2h can neither drop a particle the kernel sees nor admit one at s = 2,
  // whose weight is zero (it would pass the neighbour check and then divide by zero).
  const auto inside = [&](std::size_t J) { return std::abs(x[J] - x0) / h < 2; };
  std::size_t first = std::size_t(std::upper_bound(x.begin(), x.end(), x0 - 2 * h) - x.begin());
  std::size_t last = std::size_t(std::lower_bound(x.begin() + long(first), x.end(), x0 + 2 * h) - x.begin());
  while (first > 0 && inside(first - 1)) --first;
  while (first < last && !inside(first)) ++first;
  while (last < x.size() && inside(last)) ++last;
  while (last > first && !inside(last - 1)) --last;
  return {first, last};
}

double mean_spacing(const Vec& x) { return (x.back() - x.front()) / double(x.size() - 1); }

Vec uniform_layout(double a, double b, std::size_t n) {
  if (n < 2) fail("a layout needs n >= 2 points, got " + std::to_string(n));
  Vec x(n);
  for (std::size_t i = 0; i < n; ++i) x[i] = a + (b - a) * double(i) / double(n - 1);
  x[n - 1] = b;
  return x;
}

Vec graded_layout(double a, double b, std::size_t n, double beta) {
  if (!(beta >= 0 && beta < 1)) fail("grading beta = " + num(beta) + " must lie in [0, 1)");
  Vec x = uniform_layout(0, 1, n);
  for (double& xi : x) xi = a + (b - a) * ((1 - beta) * xi + beta * (1 - std::cos(pi * xi)) / 2);
  x[n - 1] = b;
  return x;
}

Vec jittered_layout(double a, double b, std::size_t n, double jitter, unsigned seed) {
  if (!(jitter >= 0 && jitter < 0.5)) fail("jitter = " + num(jitter) + " must lie in [0, 0.5)");
  Vec x = uniform_layout(a, b, n);
  std::mt19937 gen(seed);  // mt19937's output is fixed by the standard: same layout everywhere
  const double d = (b - a) / double(n - 1);
  for (std::size_t i = 1; i + 1 < n; ++i) x[i] += jitter * d * (2 * (gen() / 4294967296.0) - 1);
  return x;
}

Vec with_virtual(const Vec& x, std::size_t k) {
  const std::size_t N = x.size();
  if (N < 2) fail("virtual points continue the end spacing: need n >= 2 points, got " + std::to_string(N));
  const double dL = x[1] - x[0], dR = x[N - 1] - x[N - 2];
  Vec e;
  e.reserve(N + 2 * k);
  for (std::size_t m = k; m >= 1; --m) e.push_back(x[0] - double(m) * dL);
  e.insert(e.end(), x.begin(), x.end());
  for (std::size_t m = 1; m <= k; ++m) e.push_back(x[N - 1] + double(m) * dR);
  return e;
}

// ---- Eq. 3 and Eq. 5 ------------------------------------------------------------------------
namespace {
// The values a fitted value reads, u_J for J in [first, last): checked there only, so that an
// evaluation stays O(neighbours).
void check_values(const Particles& P, const Vec& u, std::size_t first, std::size_t last) {
  if (u.size() != P.size())
    fail("got " + std::to_string(u.size()) + " values for " + std::to_string(P.size()) + " particles");
  for (std::size_t J = first; J < last; ++J)
    if (!std::isfinite(u[J]))
      fail("value u[" + std::to_string(J) + "] = " + num(u[J]) + " at x = " + num(P.x[J]) + " is not finite");
}
}  // namespace

double sph_value(const Particles& P, const Vec& u, double x0) {
  const auto [first, last] = P.near(x0);
  check_values(P, u, first, last);
  double sum = 0;  // Eq. 3: Σ u_J w(x0 − x_J) Δx_J
  for (std::size_t J = first; J < last; ++J) sum += u[J] * w(std::abs(x0 - P.x[J]) / P.h, P.h) * P.dx[J];
  return sum;
}

double cspm_value(const Particles& P, const Vec& u, double x0) {
  const auto [first, last] = P.near(x0);
  check_values(P, u, first, last);
  double num_ = 0, den = 0;  // Eq. 5: Σ u_J w Δx_J / Σ w Δx_J, the truncated kernel's area
  for (std::size_t J = first; J < last; ++J) {
    const double wdx = w(std::abs(x0 - P.x[J]) / P.h, P.h) * P.dx[J];
    num_ += u[J] * wdx;
    den += wdx;
  }
  if (den == 0) fail("no particle within 2h = " + num(2 * P.h) + " of x = " + num(x0) + " (Eq. 5 divides by zero); use a larger h");
  return num_ / den;
}

// ---- Operators --------------------------------------------------------------------------
namespace {
Operator empty_operator(std::size_t n) {
  Operator D;
  D.start.reserve(n + 1);
  D.start.push_back(0);
  D.bL.assign(n, 0);
  D.bR.assign(n, 0);
  return D;
}
void end_row(Operator& D) { D.start.push_back(D.col.size()); }

// Eq. 10 and Eq. 12 divide by sums that vanish when particle I has no neighbour in 2h.
void need_neighbour(const Particles& P, std::size_t I, std::size_t first, std::size_t last,
                    std::size_t count, const char* eq) {
  if (last - first >= count + 1) return;
  Vec d;  // distances to the nearest particles on both sides: 2h must exceed the count-th
  for (std::size_t k = 1; k <= count; ++k) {
    if (I >= k) d.push_back(P.x[I] - P.x[I - k]);
    if (I + k < P.size()) d.push_back(P.x[I + k] - P.x[I]);
  }
  std::sort(d.begin(), d.end());
  const std::string need = d.size() >= count ? "; use a larger h: 2h must exceed " + num(d[count - 1]) +
                                                   (count == 1 ? ", the distance to its nearest particle"
                                                               : ", the distance to its second-nearest particle")
                                             : "; there are too few particles for it";
  fail("particle " + std::to_string(I) + " at x = " + num(P.x[I]) + " has " + std::to_string(last - first - 1) +
       " neighbour(s) within 2h = " + num(2 * P.h) + " but " + eq + " needs " + std::to_string(count) + need);
}

// Eq. 10's coefficients for row I: u_x,I = Σ_J e_J u_J with
//   e_J = W_J Δx_J / D (J ≠ I), e_I = −Σ_J W_J Δx_J / D, D = Σ_J (x_J − x_I) W_J Δx_J, W = ∂w_IJ/∂x.
void cspm_dx_row(const Particles& P, std::size_t I, std::size_t first, std::size_t last, Vec& e) {
  need_neighbour(P, I, first, last, 1, "Eq. 10");
  e.assign(last - first, 0);
  double D = 0, sum = 0;
  for (std::size_t J = first; J < last; ++J) {
    const double Wdx = dw_dx(P.x[I], P.x[J], P.h) * P.dx[J];
    e[J - first] = Wdx;
    sum += Wdx;
    D += (P.x[J] - P.x[I]) * Wdx;
  }
  e[I - first] -= sum;
  for (double& v : e) v /= D;
}
}  // namespace

namespace {
// compress()'s shared stencil on its rows: out_i = Σ_k c_k u_{i+k} (both arrays already offset).
// A width fixed at compile time lets the compiler keep the coefficients in registers; h/Δx
// from 1 to 2 gives widths 3 to 7.
template <std::size_t W>
void stencil_rows(const double* c, const double* u, double* out, std::size_t rows) {
  for (std::size_t i = 0; i < rows; ++i) {
    double sum = 0;
    for (std::size_t k = 0; k < W; ++k) sum += c[k] * u[i + k];
    out[i] = sum;
  }
}
void stencil_rows(std::size_t w, const double* c, const double* u, double* out, std::size_t rows) {
  switch (w) {
    case 3: return stencil_rows<3>(c, u, out, rows);
    case 5: return stencil_rows<5>(c, u, out, rows);
    case 7: return stencil_rows<7>(c, u, out, rows);
  }
  for (std::size_t i = 0; i < rows; ++i) {
    double sum = 0;
    for (std::size_t k = 0; k < w; ++k) sum += c[k] * u[i + k];
    out[i] = sum;
  }
}
}  // namespace

void apply(const Operator& D, const Vec& u, Vec& out, double gL, double gR) {
  const std::size_t n = D.rows();
  out.resize(n);
  for (std::size_t I = 0; I < n; ++I) {
    if (I == D.run_first && D.run_last > D.run_first) {  // the shared stencil: no indices to read
      stencil_rows(D.run_c.size(), D.run_c.data(), u.data() + (long(I) + D.run_from), out.data() + I,
                   D.run_last - I);
      I = D.run_last;
      if (I == n) break;
    }
    double sum = D.bL[I] * gL + D.bR[I] * gR;
    for (std::size_t k = D.start[I]; k < D.start[I + 1]; ++k) sum += D.c[k] * u[D.col[k]];
    out[I] = sum;
  }
}
Vec apply(const Operator& D, const Vec& u, double gL, double gR) {
  std::size_t cols = D.run_last > D.run_first ? std::size_t(long(D.run_last - 1) + D.run_from) + D.run_c.size() : 0;
  for (std::size_t J : D.col) cols = std::max(cols, J + 1);
  if (u.size() < cols) fail("operator reads " + std::to_string(cols) + " values, got " + std::to_string(u.size()));
  for (std::size_t J = 0; J < u.size(); ++J)
    if (!std::isfinite(u[J])) fail("value u[" + std::to_string(J) + "] = " + num(u[J]) + " is not finite");
  Vec out;
  apply(D, u, out, gL, gR);
  return out;
}

Operator compress(Operator D) {
  const std::size_t n = D.rows();
  if (D.run_last > D.run_first || n < 3) return D;
  // Row I as a contiguous stencil: its first column's offset J − I and the coefficients.
  auto stencil = [&](std::size_t I, long& from, Vec& s) {
    const std::size_t a = D.start[I], b = D.start[I + 1];
    if (a == b || D.bL[I] != 0 || D.bR[I] != 0) return false;
    from = long(D.col[a]) - long(I);
    s.assign(D.col[b - 1] - D.col[a] + 1, 0);
    for (std::size_t k = a; k < b; ++k) s[D.col[k] - D.col[a]] += D.c[k];
    return true;
  };
  std::size_t best_first = 0, best_last = 0, first = 0;
  long from0 = 0, from = 0;
  Vec s0, s;
  bool open = false;  // a run that starts at row `first` with stencil (from0, s0)
  for (std::size_t I = 0; I <= n; ++I) {
    bool same = false;
    const bool has = I < n && stencil(I, from, s);
    if (has && open && from == from0 && s.size() == s0.size()) {
      double scale = 0, diff = 0;
      for (std::size_t k = 0; k < s.size(); ++k)
        scale = std::max(scale, std::abs(s0[k])), diff = std::max(diff, std::abs(s[k] - s0[k]));
      // Positions a + (b − a)i/(n − 1) carry a rounding of ε·|x| against a spacing |x|/n, so the
      // rows of a uniform layout differ by a few ε·n: that much is still "the same stencil".
      same = diff <= std::max(1e-12, 16 * 2.220446049250313e-16 * double(n)) * scale;
    }
    if (same) continue;
    if (open && I - first > best_last - best_first) best_first = first, best_last = I, D.run_from = from0, D.run_c = s0;
    open = has, first = I, from0 = from, s0 = s;
  }
  if (best_last - best_first < 3) return D;
  D.run_first = best_first, D.run_last = best_last;
  Operator C = D;  // the CSR part without the rows of the run (fresh vectors: no capacity kept)
  C.start = {0}, C.col = std::vector<std::size_t>(), C.c = Vec();
  for (std::size_t I = 0; I < n; ++I) {
    if (I < best_first || I >= best_last)
      for (std::size_t k = D.start[I]; k < D.start[I + 1]; ++k) C.col.push_back(D.col[k]), C.c.push_back(D.c[k]);
    C.start.push_back(C.col.size());
  }
  return C;
}

// Eq. 6: (∂u/∂x)_I ≈ −Σ_J u_J (∂w_IJ/∂x) Δx_J
Operator sph_dx(const Particles& P) {
  Operator D = empty_operator(P.size());
  for (std::size_t I = 0; I < P.size(); ++I) {
    const auto [first, last] = P.near(P.x[I]);
    for (std::size_t J = first; J < last; ++J) {
      if (J == I) continue;  // ∂w_II/∂x = 0
      D.col.push_back(J);
      D.c.push_back(-dw_dx(P.x[I], P.x[J], P.h) * P.dx[J]);
    }
    end_row(D);
  }
  return D;
}

// Eq. 10: (∂u/∂x)_I = Σ_J (u_J − u_I) W_IJ Δx_J / Σ_J (x_J − x_I) W_IJ Δx_J, W = ∂w_IJ/∂x
// (antisymmetric, so that the denominator stays near −1 away from the boundary).
Operator cspm_dx(const Particles& P) {
  Operator D = empty_operator(P.size());
  Vec e;
  for (std::size_t I = 0; I < P.size(); ++I) {
    const auto [first, last] = P.near(P.x[I]);
    cspm_dx_row(P, I, first, last, e);
    for (std::size_t J = first; J < last; ++J) {
      D.col.push_back(J);
      D.c.push_back(e[J - first]);
    }
    end_row(D);
  }
  return D;
}

// Eq. 11: (∂²u/∂x²)_I ≈ Σ_J u_J (∂²w_IJ/∂x²) Δx_J  (J = I included: ∂²w_II/∂x² = −2/h³)
Operator sph_dxx(const Particles& P) {
  Operator D = empty_operator(P.size());
  for (std::size_t I = 0; I < P.size(); ++I) {
    const auto [first, last] = P.near(P.x[I]);
    for (std::size_t J = first; J < last; ++J) {
      D.col.push_back(J);
      D.c.push_back(d2w_dx2(P.x[I], P.x[J], P.h) * P.dx[J]);
    }
    end_row(D);
  }
  return D;
}

// Eq. 12: (∂²u/∂x²)_I = [Σ_J (u_J − u_I) S_IJ Δx_J − (∂u/∂x)_I Σ_J (x_J − x_I) S_IJ Δx_J]
//                       / [½ Σ_J (x_J − x_I)² S_IJ Δx_J],
// S symmetric (|∂w/∂x| or w), (∂u/∂x)_I from Eq. 10 or, at an End::slope end, the datum.
// Why the paper's ends come out 0 with S = |∂w/∂x|: at an end every neighbour lies on one
// side, so S = ∓∂w/∂x there, and the first sum equals (∂u/∂x)_I (Eq. 10) times the second:
// the numerator cancels identically, whatever u is.
Operator cspm_dxx(const Particles& P, Weight weight, End left, End right) {
  const std::size_t N = P.size();
  Operator D = empty_operator(N);
  Vec e, a;
  for (std::size_t I = 0; I < N; ++I) {
    const auto [first, last] = P.near(P.x[I]);
    need_neighbour(P, I, first, last, 1, "Eq. 12");
    a.assign(last - first, 0);
    double B = 0, C = 0, sum = 0;
    for (std::size_t J = first; J < last; ++J) {
      const double r = P.x[J] - P.x[I];
      const double S = weight == Weight::absgrad ? std::abs(dw_dx(P.x[I], P.x[J], P.h))
                                                 : w(std::abs(r) / P.h, P.h);
      const double Sdx = S * P.dx[J];
      a[J - first] = Sdx;
      sum += Sdx;
      B += r * Sdx;
      C += r * r * Sdx;
    }
    a[I - first] -= sum;
    const bool slope_given = (I == 0 && left == End::slope) || (I == N - 1 && right == End::slope);
    if (slope_given) {
      e.assign(last - first, 0);
      (I == 0 ? D.bL : D.bR)[I] = -B / (C / 2);  // Eq. 17: the datum is (∂u/∂x)_I
    } else {
      cspm_dx_row(P, I, first, last, e);
    }
    for (std::size_t J = first; J < last; ++J) {
      D.col.push_back(J);
      D.c.push_back((a[J - first] - B * e[J - first]) / (C / 2));
    }
    end_row(D);
  }
  return D;
}

// MSPH (reference [3]): Eq. 8 to the quadratic term, weighted with W1 = ∂w/∂x and W2 = w:
//   A_k = Σ_J (u_J − u_I) W_kJ Δx_J = u_x B_k + ½ u_xx C_k,
//   B_k = Σ_J (x_J − x_I) W_kJ Δx_J,  C_k = Σ_J (x_J − x_I)² W_kJ Δx_J,   k = 1, 2;
// the 2×2 system gives u_x = (A1 C2 − A2 C1)/(2 det), u_xx = (B1 A2 − B2 A1)/det,
// det = (B1 C2 − B2 C1)/2. Any quadratic satisfies it exactly, so it is reproduced exactly.
std::pair<Operator, Operator> msph_dx_dxx(const Particles& P) {
  const std::size_t N = P.size();
  Operator Dx = empty_operator(N), Dxx = empty_operator(N);
  Vec a1, a2;
  for (std::size_t I = 0; I < N; ++I) {
    const auto [first, last] = P.near(P.x[I]);
    need_neighbour(P, I, first, last, 2, "MSPH");
    a1.assign(last - first, 0);
    a2.assign(last - first, 0);
    double B1 = 0, B2 = 0, C1 = 0, C2 = 0, s1 = 0, s2 = 0;
    for (std::size_t J = first; J < last; ++J) {
      const double r = P.x[J] - P.x[I];
      const double W1 = dw_dx(P.x[I], P.x[J], P.h) * P.dx[J], W2 = w(std::abs(r) / P.h, P.h) * P.dx[J];
      a1[J - first] = W1, a2[J - first] = W2;
      s1 += W1, s2 += W2;
      B1 += r * W1, B2 += r * W2, C1 += r * r * W1, C2 += r * r * W2;
    }
    a1[I - first] -= s1, a2[I - first] -= s2;
    const double det = (B1 * C2 - B2 * C1) / 2;
    if (!(std::abs(det) > 1e-12 * (std::abs(B1 * C2) + std::abs(B2 * C1)) / 2))
      fail("MSPH's 2x2 system is singular at particle " + std::to_string(I) + " (x = " + num(P.x[I]) +
           "); use a larger h");
    for (std::size_t J = first; J < last; ++J) {
      const double A1 = a1[J - first], A2 = a2[J - first];
      Dx.col.push_back(J), Dxx.col.push_back(J);
      Dx.c.push_back((A1 * C2 - A2 * C1) / (2 * det));
      Dxx.c.push_back((B1 * A2 - B2 * A1) / det);
    }
    end_row(Dx), end_row(Dxx);
  }
  return {Dx, Dxx};
}

// ---- Ghost particles ---------------------------------------------------------------------
std::size_t ghosts_needed(const Vec& x, double h, bool left) {
  const std::size_t N = x.size();
  // One reflection covers at most the length of the layout: a support 2h beyond that would
  // need mirrors of mirrors, and cutting it short breaks the scheme's energy identity.
  if (!(2 * h <= x[N - 1] - x[0]))
    fail("the support 2h = " + num(2 * h) + " is longer than the layout (" + num(x[N - 1] - x[0]) +
         "): mirror particles cannot cover it; use h <= " + num((x[N - 1] - x[0]) / 2));
  std::size_t k = 0;  // mirrors closer than 2h to the end, plus one so the outermost ghost's
  while (k + 1 < N && (left ? x[k + 1] - x[0] : x[N - 1] - x[N - 2 - k]) < 2 * h) ++k;
  return std::min(k + 1, N - 1);  // half cell lies outside the support of every real particle
}

Vec mirrored(const Vec& x, std::size_t kL, std::size_t kR) {
  const std::size_t N = x.size();
  if (kL > N - 1 || kR > N - 1) fail("cannot mirror more than N - 1 = " + std::to_string(N - 1) + " particles");
  Vec e;
  e.reserve(N + kL + kR);
  for (std::size_t m = kL; m >= 1; --m) e.push_back(2 * x[0] - x[m]);
  e.insert(e.end(), x.begin(), x.end());
  for (std::size_t m = 1; m <= kR; ++m) e.push_back(2 * x[N - 1] - x[N - 1 - m]);
  return e;
}

Operator fold_ghosts(const Operator& E, std::size_t kL, std::size_t kR, Reflect left, Reflect right) {
  if (E.run_last > E.run_first) fail("fold_ghosts needs the operator before compress()");
  const std::size_t N = E.rows() - kL - kR;
  Operator D = empty_operator(N);
  Vec row(N, 0);  // one row gathered densely: a ghost's entry lands on its mirror's column
  std::vector<std::size_t> touched;
  std::vector<char> seen(N, 0);
  for (std::size_t I = 0; I < N; ++I) {
    auto add = [&](std::size_t J, double c) {
      if (!seen[J]) seen[J] = 1, touched.push_back(J);
      row[J] += c;
    };
    for (std::size_t k = E.start[kL + I]; k < E.start[kL + I + 1]; ++k) {
      const std::size_t j = E.col[k];
      const double c = E.c[k];
      if (j < kL) {  // left ghost j mirrors real particle kL − j
        add(kL - j, left == Reflect::odd ? -c : c);
        if (left == Reflect::odd) D.bL[I] += 2 * c;
      } else if (j >= kL + N) {  // right ghost mirrors real particle N − 2 − (j − kL − N)
        add(N - 2 - (j - kL - N), right == Reflect::odd ? -c : c);
        if (right == Reflect::odd) D.bR[I] += 2 * c;
      } else {
        add(j - kL, c);
      }
    }
    std::sort(touched.begin(), touched.end());
    for (std::size_t J : touched) {
      D.col.push_back(J);
      D.c.push_back(row[J]);
      row[J] = 0, seen[J] = 0;
    }
    touched.clear();
    end_row(D);
  }
  return D;
}

// ---- Time updates -------------------------------------------------------------------------
namespace {
void axpy(Vec& y, double a, const Vec& x) {
  for (std::size_t i = 0; i < y.size(); ++i) y[i] += a * x[i];
}
}  // namespace

void step(Integrator method, const TwoFields& S, double t, double dt, Vec& p, Vec& q, Vec& p_rate) {
  thread_local Vec p_dot, q_dot;
  switch (method) {
    case Integrator::euler:  // both rates from the old state
      S.P(t, q, p_dot);
      S.Q(t, p, q_dot);
      axpy(p, dt, p_dot), axpy(q, dt, q_dot);
      S.fix_p(t + dt, p), S.fix_q(t + dt, q);
      break;
    case Integrator::symplectic:  // p from the old q, then q from the new p
      S.P(t, q, p_dot);
      axpy(p, dt, p_dot), S.fix_p(t + dt, p);
      S.Q(t + dt, p, q_dot);
      axpy(q, dt, q_dot), S.fix_q(t + dt, q);
      break;
    case Integrator::leapfrog:  // half kick, drift, half kick; the last P is the next step's first
      if (p_rate.size() != p.size()) S.P(t, q, p_rate);
      axpy(p, dt / 2, p_rate), S.fix_p(t + dt / 2, p);
      S.Q(t + dt / 2, p, q_dot);
      axpy(q, dt, q_dot), S.fix_q(t + dt, q);
      S.P(t + dt, q, p_rate);
      axpy(p, dt / 2, p_rate), S.fix_p(t + dt, p);
      break;
  }
}
void step(Integrator method, const TwoFields& S, double t, double dt, Vec& p, Vec& q) {
  thread_local Vec p_rate;  // nothing kept between steps: leapfrog evaluates P twice
  p_rate.clear();
  step(method, S, t, dt, p, q, p_rate);
}

void step(Integrator method, const OneField& S, double t, double dt, Vec& u, Vec& u_prev) {
  thread_local Vec u_dot;
  S.F(t, u, u_dot);
  if (method == Integrator::leapfrog && u_prev.size() == u.size()) {
    for (std::size_t i = 0; i < u.size(); ++i) {  // u^{n+1} = u^{n−1} + 2Δt F(u^n)
      const double next = u_prev[i] + 2 * dt * u_dot[i];
      u_prev[i] = u[i];
      u[i] = next;
    }
  } else {
    if (method == Integrator::leapfrog) u_prev = u;
    axpy(u, dt, u_dot);
  }
  S.fix(t + dt, u);
}

double spectral_radius(const std::function<void(const Vec&, Vec&)>& A, std::size_t n, int iterations) {
  Vec x(n), y, z;
  for (std::size_t i = 0; i < n; ++i) x[i] = std::sin(1.0 + 12.9898 * double(i));  // no symmetry
  double log_growth = 0;
  int counted = 0;
  for (int k = 0; k < iterations; ++k) {
    double nx = 0, nz = 0;
    for (double v : x) nx += v * v;
    A(x, y);
    A(y, z);
    for (double v : z) nz += v * v;
    if (nz == 0) return 0;
    if (2 * k >= iterations) {  // average log |λ|² over the second half: the transient is gone
      log_growth += 0.5 * std::log(nz / nx);
      ++counted;
    }
    const double scale = 1 / std::sqrt(nz);
    for (std::size_t i = 0; i < n; ++i) x[i] = z[i] * scale;
  }
  return std::exp(log_growth / (2 * counted));
}

}  // namespace sph
