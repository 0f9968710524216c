// sph.cpp — the formulas of sph.hpp, in the same order.
#include "sph.hpp"

#include <algorithm>
#include <cmath>
#include <random>
#include <sstream>
#include <stdexcept>

namespace sph {

namespace {
const double pi = 3.14159265358979323846;

std::string num(double v, int digits = 17) {  // 17 digits: a number in a message can be pasted back
  std::ostringstream os; os.precision(digits); os << v; return os.str(); }
std::string bound(double v) {  // a remedy's bound: four digits, rounded down so that it holds
  double s = std::pow(10, 3 - std::floor(std::log10(v))); return num(std::floor(v * s) / s, 4); }
[[noreturn]] void fail(const std::string& what) { throw std::invalid_argument("sph: " + what); }
double pos(double a) { return a > 0 ? a : 0; }  // (a)₊
double p2(double a) { return a * a; }
double p3(double a) { return a * a * a; }
double p4(double a) { return p2(p2(a)); }
double p5(double a) { return p4(a) * a; }

// ---- Eq. 4: the cubic spline and its first two derivatives in s -------------------------
double cubic_f(double s, int) {
  return s < 1 ? 2.0 / 3 - s * s + 0.5 * s * s * s : s < 2 ? p3(2 - s) / 6 : 0;
}
double cubic_fs(double s, int) { return s < 1 ? -2 * s + 1.5 * s * s : s < 2 ? -p2(2 - s) / 2 : 0; }
double cubic_fss(double s, int) { return s < 1 ? -2 + 3 * s : s < 2 ? 2 - s : 0; }

// Schoenberg's quintic spline and Wendland C2 (their formulas: sph.hpp).
double quintic_f(double s, int) {
  return p5(pos(3 - s)) - 6 * p5(pos(2 - s)) + 15 * p5(pos(1 - s));
}
double quintic_fs(double s, int) {
  return -5 * (p4(pos(3 - s)) - 6 * p4(pos(2 - s)) + 15 * p4(pos(1 - s)));
}
double quintic_fss(double s, int) {
  return 20 * (p3(pos(3 - s)) - 6 * p3(pos(2 - s)) + 15 * p3(pos(1 - s)));
}

// Wendland C2 in q = s/2: 1D (1 − q)₊³(3q + 1), 2D/3D (1 − q)₊⁴(4q + 1); d/ds = ½ d/dq.
double wendland_f(double s, int d) {
  const double q = s / 2, a = pos(1 - q);
  return d == 1 ? p3(a) * (3 * q + 1) : p4(a) * (4 * q + 1);
}
// f_s: 1D −6q(1 − q)², 2D/3D −10q(1 − q)³; f_ss: 1D −3(1 − q)(1 − 3q), 2D/3D −5(1 − q)²(1 − 4q)
double wendland_fs(double s, int d) {
  const double q = s / 2, a = pos(1 - q);
  return d == 1 ? -6 * q * p2(a) : -10 * q * p3(a);
}
double wendland_fss(double s, int d) {
  const double q = s / 2, a = pos(1 - q);
  return d == 1 ? -3 * a * (1 - 3 * q) : -5 * p2(a) * (1 - 4 * q);
}
}  // namespace

const Kernel cubic = {"cubic", 2, cubic_f, cubic_fs, cubic_fss, {1, 15 / (7 * pi), 3 / (2 * pi)}};
const Kernel quintic = {"quintic", 3, quintic_f, quintic_fs, quintic_fss,
                        {1.0 / 120, 7 / (478 * pi), 1 / (120 * pi)}};
const Kernel wendland_c2 = {"wendland_c2", 2, wendland_f, wendland_fs, wendland_fss,
                            {5.0 / 8, 7 / (4 * pi), 21 / (16 * pi)}};

const std::vector<const Kernel*>& kernels() {
  static const std::vector<const Kernel*> all = {&cubic, &quintic, &wendland_c2};
  return all;
}
const Kernel& kernel_named(const std::string& name) {
  std::string known;
  for (const Kernel* K : kernels()) {
    if (name == K->name) return *K;
    known += (known.empty() ? "" : "|") + std::string(K->name);
  }
  fail("unknown kernel '" + name + "' (known: " + known + ")");
}

double Kernel::alpha(int d, double h) const {
  if (d < 1 || d > 3) fail("dimension d = " + std::to_string(d) + " is not 1, 2 or 3");
  return alpha_h[d - 1] / (d == 1 ? h : d == 2 ? h * h : h * h * h);
}
double Kernel::w(double s, double h, int d) const {
  return s < support ? alpha(d, h) * f(s, d) : 0;
}
double Kernel::dw_ds(double s, double h, int d) const {
  return s < support ? alpha(d, h) * f_s(s, d) : 0;
}
double Kernel::d2w_ds2(double s, double h, int d) const {
  return s < support ? alpha(d, h) * f_ss(s, d) : 0;
}

// ---- Particles and cells ----------------------------------------------------------------
Particles::Particles(Vec positions, double h_, const Kernel& K_)
    : x(std::move(positions)), h(h_), K(K_) {
  const std::size_t N = x.size();
  if (N < 2) fail("need at least two particles, got " + std::to_string(N));
  for (std::size_t J = 0; J < N; ++J) {
    if (!std::isfinite(x[J]))
      fail("position x[" + std::to_string(J) + "] = " + num(x[J]) + " is not finite");
    if (J > 0 && !(x[J] > x[J - 1]))
      fail("positions must be strictly increasing, but x[" + std::to_string(J) + "] = " +
           num(x[J]) + " does not exceed x[" + std::to_string(J - 1) + "] = " + num(x[J - 1]));
  }
  if (!(std::isfinite(h) && h > 0))
    fail("smoothing length h = " + num(h) + " must be finite and > 0");
  // Δx_J: the average distance to the points on either side (Eq. 3); half cells at the ends.
  dx.resize(N);
  dx[0] = (x[1] - x[0]) / 2;
  dx[N - 1] = (x[N - 1] - x[N - 2]) / 2;
  for (std::size_t J = 1; J + 1 < N; ++J) dx[J] = (x[J + 1] - x[J - 1]) / 2;
}

std::pair<std::size_t, std::size_t> Particles::near(double x0) const {
  // Binary search on x0 ± support, then the edges settled with the kernel's own test
  // s < support, so that rounding in x0 ± support can neither drop a particle the kernel
  // sees nor admit one at s = support, whose weight is zero (it would pass the neighbour
  // check and then divide by zero).
  const double r = support();
  const auto inside = [&](std::size_t J) { return std::abs(x[J] - x0) / h < K.support; };
  std::size_t first = std::size_t(std::upper_bound(x.begin(), x.end(), x0 - r) - x.begin());
  std::size_t last =
      std::size_t(std::lower_bound(x.begin() + long(first), x.end(), x0 + r) - x.begin());
  while (first > 0 && inside(first - 1)) --first;
  while (first < last && !inside(first)) ++first;
  while (last < x.size() && inside(last)) ++last;
  while (last > first && !inside(last - 1)) --last;
  return {first, last};
}

std::pair<std::size_t, std::size_t> Particles::neighbours(std::size_t I) const {
  std::size_t first = I, last = I + 1;  // the same test as near(), walking from I: O(neighbours)
  while (first > 0 && std::abs(x[first - 1] - x[I]) / h < K.support) --first;
  while (last < x.size() && std::abs(x[last] - x[I]) / h < K.support) ++last;
  return {first, last};
}

double Particles::w(double x0, std::size_t J) const { return K.w(std::abs(x0 - x[J]) / h, h); }
// Eq. 7: ∂w/∂x = (∂s/∂x)(∂w/∂s), ∂s/∂x = sign(x − x_I)/h, taken at x = x_J.
double Particles::dw_dx(std::size_t I, std::size_t J) const {
  const double r = x[J] - x[I];
  return r == 0 ? 0 : (r > 0 ? 1 : -1) * K.dw_ds(std::abs(r) / h, h) / h;
}
// Differentiating twice brings sign(·)² = 1: the second derivative is symmetric.
double Particles::d2w_dx2(std::size_t I, std::size_t J) const {
  return K.d2w_ds2(std::abs(x[J] - x[I]) / h, h) / (h * h);
}

double mean_spacing(const Vec& x) { return (x.back() - x.front()) / double(x.size() - 1); }

Vec uniform_layout(double a, double b, std::size_t n) {
  if (n < 2) fail("a layout needs n >= 2 points, got " + std::to_string(n));
  Vec x(n);
  for (std::size_t i = 0; i < n; ++i) x[i] = a + (b - a) * double(i) / double(n - 1);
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

// ---- Eq. 3 and Eq. 5 ------------------------------------------------------------------------
namespace {
// The values a fitted value reads, u_J for J in [first, last): checked there only, so that an
// evaluation stays O(neighbours).
void check_values(const Particles& P, const Vec& u, std::size_t first, std::size_t last) {
  if (u.size() != P.size())
    fail("got " + std::to_string(u.size()) + " values for " + std::to_string(P.size()) +
         " particles");
  for (std::size_t J = first; J < last; ++J)
    if (!std::isfinite(u[J]))
      fail("value u[" + std::to_string(J) + "] = " + num(u[J]) + " at x = " + num(P.x[J]) +
           " is not finite");
}
}  // namespace

double sph_value(const Particles& P, const Vec& u, double x0) {
  const auto [first, last] = P.near(x0);
  check_values(P, u, first, last);
  double sum = 0;  // Eq. 3: Σ u_J w(x0 − x_J) Δx_J
  for (std::size_t J = first; J < last; ++J) sum += u[J] * P.w(x0, J) * P.dx[J];
  return sum;
}

double cspm_value(const Particles& P, const Vec& u, double x0) {
  const auto [first, last] = P.near(x0);
  check_values(P, u, first, last);
  double num_ = 0, den = 0;  // Eq. 5: Σ u_J w Δx_J / Σ w Δx_J, the truncated kernel's area
  for (std::size_t J = first; J < last; ++J) {
    num_ += u[J] * P.w(x0, J) * P.dx[J];
    den += P.w(x0, J) * P.dx[J];
  }
  if (den == 0)
    fail("no particle within the support " + num(P.support()) + " of x = " + num(x0) +
         " (Eq. 5 divides by zero); use a larger h");
  return num_ / den;
}

// ---- Operators ----------------------------------------------------------------------------
Operator::Operator(std::vector<std::size_t> first_, std::size_t width_)
    : width(width_), first(std::move(first_)), c(first.size() * width_, 0) {}

double& Operator::at(std::size_t I, std::size_t J) {
  if (J < first[I] || J >= first[I] + width)
    fail("column " + std::to_string(J) + " lies outside row " + std::to_string(I) + "'s window");
  return c[I * width + (J - first[I])];
}

void Operator::apply(const Vec& u, Vec& out, double gL, double gR) const {
  out.assign(rows(), 0);
  apply_add(u, out, 1, gL, gR);
}
void Operator::apply_add(const Vec& u, Vec& out, double a, double gL, double gR) const {
  for (std::size_t I = 0; I < rows(); ++I) {
    double sum = 0;  // out_I += a·Σ_k c_Ik u_{first_I + k}
    for (std::size_t k = 0; k < width; ++k) sum += c[I * width + k] * u[first[I] + k];
    out[I] += a * sum;
  }
  for (std::size_t I = 0; I < bL.size(); ++I) out[I] += a * bL[I] * gL;
  for (std::size_t k = 0; k < bR.size(); ++k) out[rows() - 1 - k] += a * bR[k] * gR;
}
Vec Operator::apply(const Vec& u, double gL, double gR) const {
  const std::size_t cols = rows() ? first.back() + width : 0;
  if (u.size() < cols)
    fail("operator reads " + std::to_string(cols) + " values, got " + std::to_string(u.size()));
  for (std::size_t J = 0; J < u.size(); ++J)
    if (!std::isfinite(u[J]))
      fail("value u[" + std::to_string(J) + "] = " + num(u[J]) + " is not finite");
  Vec out;
  apply(u, out, gL, gR);
  return out;
}
Operator& Operator::scale(double s) {
  for (Vec* v : {&c, &bL, &bR})
    for (double& x : *v) x *= s;
  return *this;
}

Operator neighbour_operator(const Particles& P) {
  const std::size_t N = P.size();
  std::vector<std::size_t> first(N);
  std::size_t width = 1;
  for (std::size_t I = 0; I < N; ++I) {
    const auto [a, b] = P.neighbours(I);
    first[I] = a; width = std::max(width, b - a);
  }
  for (std::size_t& f : first) f = std::min(f, N - width);  // windows stay inside [0, N)
  return Operator(std::move(first), width);
}

namespace {
// Eq. 10 and Eq. 12 divide by sums that vanish when particle I has no neighbour in the support.
void need_neighbour(const Particles& P, std::size_t I, std::size_t first, std::size_t last,
                    std::size_t count, const char* eq) {
  if (last - first >= count + 1) return;
  Vec d;  // distances to the nearest particles on both sides: the support must exceed the count-th
  for (std::size_t k = 1; k <= count; ++k) {
    if (I >= k) d.push_back(P.x[I] - P.x[I - k]);
    if (I + k < P.size()) d.push_back(P.x[I + k] - P.x[I]);
  }
  std::sort(d.begin(), d.end());
  const std::string need = d.size() >= count
                               ? "; use a larger h: the support must exceed " + num(d[count - 1]) +
                                     (count == 1 ? ", the distance to its nearest particle"
                                                 : ", the distance to its second-nearest particle")
                               : "; there are too few particles for it";
  fail("particle " + std::to_string(I) + " at x = " + num(P.x[I]) + " has " +
       std::to_string(last - first - 1) + " neighbour(s) within the support " + num(P.support()) +
       " (" + P.K.name + " kernel) but " + eq + " needs " + std::to_string(count) + need);
}

// Eq. 10's coefficients for row I, e_J for J in [first, last): u_x,I = Σ_J e_J u_J with
//   e_J = W_J Δx_J / D (J ≠ I), e_I = −Σ_J W_J Δx_J / D,
//   D = Σ_J (x_J − x_I) W_J Δx_J, W = ∂w_IJ/∂x.
void cspm_dx_row(const Particles& P, std::size_t I, std::size_t first, std::size_t last, Vec& e) {
  need_neighbour(P, I, first, last, 1, "Eq. 10");
  e.assign(last - first, 0);
  double D = 0, sum = 0;
  for (std::size_t J = first; J < last; ++J) {
    const double Wdx = P.dw_dx(I, J) * P.dx[J];
    e[J - first] = Wdx;
    sum += Wdx;
    D += (P.x[J] - P.x[I]) * Wdx;
  }
  e[I - first] -= sum;
  for (double& v : e) v /= D;
}
}  // namespace

// ---- Eq. 6 and Eq. 10: first derivatives -----------------------------------------------------
// Eq. 6: (∂u/∂x)_I ≈ −Σ_J u_J (∂w_IJ/∂x) Δx_J
Operator sph_dx(const Particles& P) {
  Operator D = neighbour_operator(P);
  for (std::size_t I = 0; I < P.size(); ++I) {
    const auto [first, last] = P.neighbours(I);
    for (std::size_t J = first; J < last; ++J)
      D.at(I, J) = -P.dw_dx(I, J) * P.dx[J];  // ∂w_II/∂x = 0
  }
  return D;
}

// Eq. 10: (∂u/∂x)_I = Σ_J (u_J − u_I) W_IJ Δx_J / Σ_J (x_J − x_I) W_IJ Δx_J,
// W = ∂w_IJ/∂x, antisymmetric: the denominator stays near −1 away from the boundary.
Operator cspm_dx(const Particles& P) {
  Operator D = neighbour_operator(P);
  Vec e;
  for (std::size_t I = 0; I < P.size(); ++I) {
    const auto [first, last] = P.neighbours(I);
    cspm_dx_row(P, I, first, last, e);
    for (std::size_t J = first; J < last; ++J) D.at(I, J) = e[J - first];
  }
  return D;
}

// ---- Eq. 11 and Eq. 12: second derivatives ---------------------------------------------------
// Eq. 11: (∂²u/∂x²)_I ≈ Σ_J u_J (∂²w_IJ/∂x²) Δx_J
// (J = I included: ∂²w_II/∂x² = α f''(0)/h²)
Operator sph_dxx(const Particles& P) {
  Operator D = neighbour_operator(P);
  for (std::size_t I = 0; I < P.size(); ++I) {
    const auto [first, last] = P.neighbours(I);
    for (std::size_t J = first; J < last; ++J) D.at(I, J) = P.d2w_dx2(I, J) * P.dx[J];
  }
  return D;
}

// Eq. 12: (∂²u/∂x²)_I = [Σ_J (u_J − u_I) S_IJ Δx_J
//                        − (∂u/∂x)_I Σ_J (x_J − x_I) S_IJ Δx_J]
//                       / [½ Σ_J (x_J − x_I)² S_IJ Δx_J],
// S symmetric (|∂w/∂x| or w), (∂u/∂x)_I from Eq. 10 or, at an End::slope end, the datum.
// The paper's zeros with S = |∂w/∂x|: at an end S = ∓∂w/∂x (one-sided), so the first sum
// is (∂u/∂x)_I (Eq. 10) times the second and the numerator cancels for any u.
Operator cspm_dxx(const Particles& P, Weight weight, End left, End right) {
  const std::size_t N = P.size();
  Operator D = neighbour_operator(P);
  Vec e, a;
  for (std::size_t I = 0; I < N; ++I) {
    const auto [first, last] = P.neighbours(I);
    need_neighbour(P, I, first, last, 1, "Eq. 12");
    a.assign(last - first, 0);
    double B = 0, C = 0, sum = 0;
    for (std::size_t J = first; J < last; ++J) {
      const double r = P.x[J] - P.x[I];
      const double S = weight == Weight::absgrad ? std::abs(P.dw_dx(I, J)) : P.w(P.x[I], J);
      a[J - first] = S * P.dx[J];
      sum += S * P.dx[J];
      B += r * S * P.dx[J];
      C += r * r * S * P.dx[J];
    }
    a[I - first] -= sum;
    const bool slope_given = (I == 0 && left == End::slope) || (I == N - 1 && right == End::slope);
    if (slope_given) {
      e.assign(last - first, 0);
      (I == 0 ? D.bL : D.bR).assign(1, -B / (C / 2));  // Eq. 17: the datum is (∂u/∂x)_I
    } else {
      cspm_dx_row(P, I, first, last, e);
    }
    for (std::size_t J = first; J < last; ++J)
      D.at(I, J) = (a[J - first] - B * e[J - first]) / (C / 2);
  }
  return D;
}

// ---- The remedies ------------------------------------------------------------------------------
Vec with_virtual(const Vec& x, std::size_t k) {
  const std::size_t N = x.size();
  if (N < 2)
    fail("virtual points continue the end spacing: need n >= 2 points, got " + std::to_string(N));
  const double dL = x[1] - x[0], dR = x[N - 1] - x[N - 2];
  Vec e;
  e.reserve(N + 2 * k);
  for (std::size_t m = k; m >= 1; --m) e.push_back(x[0] - double(m) * dL);
  e.insert(e.end(), x.begin(), x.end());
  for (std::size_t m = 1; m <= k; ++m) e.push_back(x[N - 1] + double(m) * dR);
  return e;
}

Vec graded_layout(double a, double b, std::size_t n, double beta) {
  if (!(beta >= 0 && beta < 1)) fail("grading beta = " + num(beta) + " must lie in [0, 1)");
  Vec x = uniform_layout(0, 1, n);
  for (double& xi : x) xi = a + (b - a) * ((1 - beta) * xi + beta * (1 - std::cos(pi * xi)) / 2);
  x[n - 1] = b;
  return x;
}

// MSPH (reference [3]): Eq. 8 to the quadratic term, weighted with W1 = ∂w/∂x and W2 = w:
//   A_k = Σ_J (u_J − u_I) W_kJ Δx_J = u_x B_k + ½ u_xx C_k,
//   B_k = Σ_J (x_J − x_I) W_kJ Δx_J,  C_k = Σ_J (x_J − x_I)² W_kJ Δx_J,   k = 1, 2;
// the 2×2 system gives u_x = (A1 C2 − A2 C1)/(2 det), u_xx = (B1 A2 − B2 A1)/det,
// det = (B1 C2 − B2 C1)/2. Any quadratic satisfies it exactly, so it is reproduced exactly.
std::pair<Operator, Operator> msph_dx_dxx(const Particles& P) {
  const std::size_t N = P.size();
  Operator Dx = neighbour_operator(P), Dxx = Dx;
  Vec a1, a2;
  for (std::size_t I = 0; I < N; ++I) {
    const auto [first, last] = P.neighbours(I);
    need_neighbour(P, I, first, last, 2, "MSPH");
    a1.assign(last - first, 0);
    a2.assign(last - first, 0);
    double B1 = 0, B2 = 0, C1 = 0, C2 = 0, s1 = 0, s2 = 0;
    for (std::size_t J = first; J < last; ++J) {
      const double r = P.x[J] - P.x[I];
      const double W1 = P.dw_dx(I, J) * P.dx[J], W2 = P.w(P.x[I], J) * P.dx[J];
      a1[J - first] = W1; a2[J - first] = W2;
      s1 += W1; s2 += W2;
      B1 += r * W1; B2 += r * W2; C1 += r * r * W1; C2 += r * r * W2;
    }
    a1[I - first] -= s1; a2[I - first] -= s2;
    const double det = (B1 * C2 - B2 * C1) / 2;
    if (!(std::abs(det) > 1e-12 * (std::abs(B1 * C2) + std::abs(B2 * C1)) / 2))
      fail("MSPH's 2x2 system is singular at particle " + std::to_string(I) +
           " (x = " + num(P.x[I]) + "); use a larger h");
    for (std::size_t J = first; J < last; ++J) {
      const double A1 = a1[J - first], A2 = a2[J - first];
      Dx.at(I, J) = (A1 * C2 - A2 * C1) / (2 * det);
      Dxx.at(I, J) = (B1 * A2 - B2 * A1) / det;
    }
  }
  return {std::move(Dx), std::move(Dxx)};
}

// ---- Ghost particles ---------------------------------------------------------------------
std::size_t ghosts_needed(const Vec& x, double support, bool left) {
  const std::size_t N = x.size();
  // One reflection covers at most the length of the layout: a support beyond that would
  // need mirrors of mirrors, and cutting it short breaks the scheme's energy identity.
  if (!(support <= x[N - 1] - x[0]))
    fail("the kernel's support " + num(support) + " is longer than the layout (" +
         num(x[N - 1] - x[0]) + "): its mirrors cannot cover it; use a smaller h");
  // The mirrors closer than the support to the end, plus one, so that the outermost ghost's half
  // cell lies outside the support of every real particle.
  std::size_t k = 0;
  while (k + 1 < N && (left ? x[k + 1] - x[0] : x[N - 1] - x[N - 2 - k]) < support) ++k;
  return std::min(k + 1, N - 1);
}

Vec mirrored(const Vec& x, std::size_t kL, std::size_t kR) {
  const std::size_t N = x.size();
  if (kL > N - 1 || kR > N - 1)
    fail("cannot mirror more than N - 1 = " + std::to_string(N - 1) + " particles");
  Vec e;
  e.reserve(N + kL + kR);
  for (std::size_t m = kL; m >= 1; --m) e.push_back(2 * x[0] - x[m]);
  e.insert(e.end(), x.begin(), x.end());
  for (std::size_t m = 1; m <= kR; ++m) e.push_back(2 * x[N - 1] - x[N - 1 - m]);
  return e;
}

namespace {
// Real row I (row kL + I of E) becomes row I, its ghost entries added onto their mirrors'
// columns. A mirror lies no farther from I than its ghost does, so the folded row still fits a
// window of E's width (or of N, when the layout is narrower). In place, E becoming the result:
// row I is written at or before where row kL + I is read.
void fold_into(Operator& E, std::size_t kL, std::size_t kR, Reflect left, Reflect right) {
  const std::size_t N = E.rows() - kL - kR, W = E.width, Wn = std::min(W, N);
  Vec row(W), bL, bR;  // boundary weights, grown only as far as ghosts reach in from each end
  std::vector<std::size_t> col(W);
  for (std::size_t I = 0; I < N; ++I) {
    const std::size_t i = kL + I, f = E.first[i];
    std::size_t lo = N, hi = 0;
    for (std::size_t k = 0; k < W; ++k) {  // column j of E → real column, sign, boundary weight
      const std::size_t j = f + k;
      double c = E.c[i * W + k];
      if (j < kL) {  // left ghost j mirrors real particle kL − j
        col[k] = kL - j;
        if (left == Reflect::odd) { bL.resize(std::max(bL.size(), I + 1)); bL[I] += 2 * c; c = -c; }
      } else if (j >= kL + N) {  // right ghost mirrors real particle N − 2 − (j − kL − N)
        col[k] = N - 2 - (j - kL - N);
        if (right == Reflect::odd) {
          bR.resize(std::max(bR.size(), N - I)); bR[N - 1 - I] += 2 * c; c = -c;
        }
      } else {
        col[k] = j - kL;
      }
      row[k] = c;
      if (c != 0) { lo = std::min(lo, col[k]); hi = std::max(hi, col[k]); }
    }
    const std::size_t fn = lo > hi ? std::min(I, N - Wn) : std::min(lo, N - Wn);
    if (lo <= hi && hi >= fn + Wn) fail("fold_ghosts: a folded row does not fit its window");
    std::fill(E.c.begin() + long(I * Wn), E.c.begin() + long((I + 1) * Wn), 0.0);  // its new place
    for (std::size_t k = 0; k < W; ++k)
      if (row[k] != 0) E.c[I * Wn + (col[k] - fn)] += row[k];
    E.first[I] = fn;
  }
  E.width = Wn; E.first.resize(N); E.c.resize(N * Wn);
  E.bL = std::move(bL); E.bR = std::move(bR);
}
// The particles of x and their mirrors at both ends, kL and kR of them (sph::assemble).
Particles with_mirrors(const Vec& x, double h, const Kernel& K, std::size_t& kL, std::size_t& kR) {
  const double r = K.support * h, length = x.back() - x.front();
  if (!(r <= length))
    fail("the support " + bound(r) + " of the " + K.name + " kernel is longer than the layout (" +
         bound(length) + "): its mirrors cannot cover it; use h <= " + bound(length / K.support) +
         " (h/dx <= " + bound((x.size() - 1) / K.support) + "), or more particles");
  kL = ghosts_needed(x, r, true); kR = ghosts_needed(x, r, false);
  return Particles(mirrored(x, kL, kR), h, K);
}
}  // namespace

Operator fold_ghosts(Operator E, std::size_t kL, std::size_t kR, Reflect left, Reflect right) {
  fold_into(E, kL, kR, left, right);
  return E;
}

Operator assemble(const Builder& build, const Vec& x, double h, const Kernel& K, Reflect left,
                  Reflect right) {
  std::size_t kL, kR;
  Operator E = build(with_mirrors(x, h, K, kL, kR));
  return fold_ghosts(std::move(E), kL, kR, left, right);
}

// ---- Time updates -------------------------------------------------------------------------
namespace {
void axpy(Vec& y, double a, const Vec& x) {
  for (std::size_t i = 0; i < y.size(); ++i) y[i] += a * x[i];
}
}  // namespace

void step(Integrator method, const TwoFields& S, double t, double dt, Vec& p, Vec& q) {
  thread_local Vec p_old;
  switch (method) {
    case Integrator::euler:  // both rates from the old state
      p_old = p;
      S.kick(t, q, dt, p);
      S.drift(t, p_old, dt, q);
      S.fix_p(t + dt, p); S.fix_q(t + dt, q);
      break;
    case Integrator::symplectic:  // p from the old q, then q from the new p
      S.kick(t, q, dt, p); S.fix_p(t + dt, p);
      S.drift(t + dt, p, dt, q); S.fix_q(t + dt, q);
      break;
    case Integrator::leapfrog:  // half kick, drift, half kick
      S.kick(t, q, dt / 2, p); S.fix_p(t + dt / 2, p);
      S.drift(t + dt / 2, p, dt, q); S.fix_q(t + dt, q);
      S.kick(t + dt, q, dt / 2, p); S.fix_p(t + dt, p);
      break;
    case Integrator::heun:
      throw std::invalid_argument(
          "heun is a one-field update (heat); the bar uses euler, symplectic or leapfrog");
  }
}

std::size_t march(Integrator method, const TwoFields& S, double t0, double dt, std::size_t steps,
                  Vec& p, Vec& q,
                  const std::function<bool(std::size_t, double, const Vec&, const Vec&)>& level) {
  const auto t = [&](std::size_t n) { return t0 + double(n) * dt; };
  if (method != Integrator::leapfrog || steps == 0) {
    for (std::size_t n = 0;; ++n) {
      if (!level(n, t(n), p, q) || n == steps) return n;
      step(method, S, t(n), dt, p, q);
    }
  }
  if (!level(0, t0, p, q)) return 0;
  S.kick(t0, q, dt / 2, p); S.fix_p(t0 + dt / 2, p);  // the opening half kick
  for (std::size_t n = 1;; ++n) {
    S.drift(t(n) - dt / 2, p, dt, q); S.fix_q(t(n), q);  // q reaches level n
    if (!level(n, t(n), p, q)) return n;
    if (n == steps) {
      S.kick(t(n), q, dt / 2, p); S.fix_p(t(n), p);  // the closing half kick
      return n;
    }
    S.kick(t(n), q, dt, p); S.fix_p(t(n) + dt / 2, p);  // two half kicks as one
  }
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
  } else if (method == Integrator::heun) {  // u^{n+1} = ½ (u + u* + Δt F(u*)), u* = u + Δt F(u)
    thread_local Vec u_star, u_star_dot;
    u_star = u;
    axpy(u_star, dt, u_dot);
    S.fix(t + dt, u_star);
    S.F(t + dt, u_star, u_star_dot);
    for (std::size_t i = 0; i < u.size(); ++i) u[i] = 0.5 * (u[i] + u_star[i] + dt * u_star_dot[i]);
  } else {
    if (method == Integrator::leapfrog) u_prev = u;
    axpy(u, dt, u_dot);
  }
  S.fix(t + dt, u);
}

}  // namespace sph
