// sph.hpp — SPH and its corrective form CSPM in one dimension, written to be read beside
// H. Ostadhossein and S. Mohammadi, "Improving the meshless SPH method for solving dynamic
// systems" (University of Tehran). docs/paper.md restates its equations; the numbers below
// are the paper's, in the paper's order:
//   kernel (Eq. 4) → cells → fitted values (Eq. 3, 5) → first derivatives (Eq. 6, 10) →
//   second derivatives (Eq. 11, 12, 17) → the remedies (virtual points, graded spacing,
//   MSPH) → ghost particles → time updates.
//
// Promise: a short, dependency-free reference, readable before fast. Every estimate of the
// paper is one function that states its formula above the code, built once as an Operator
// (row I: the coefficients of I's neighbours) and applied to any u. Leaves out: moving
// particles, 2D/3D sums (only the kernels' 2D/3D normalisation), variable h, and all a scene
// owns (its parameters, its exact solution); speed tricks live in examples/support/fast.hpp.
// Conventions (docs/paper.md, "Conventions"):
//   s = |x_I − x_J| / h; the kernel is zero for s ≥ its support κ (the cubic spline: κ = 2);
//   ∂w_IJ/∂x  = d/dx w(x_I − x) at x = x_J = sign(x_J − x_I)·(1/h)·dw/ds (antisymmetric);
//   ∂²w_IJ/∂x² = (1/h²)·d²w/ds²                                      (symmetric);
//   cells Δx_J = (x_{J+1} − x_{J−1})/2 inside, half cells at the two ends.
// Bad input throws std::invalid_argument with a message that names the value.
#pragma once
#include <cstddef>
#include <functional>
#include <string>
#include <utility>
#include <vector>

namespace sph {

using Vec = std::vector<double>;

// ---------------------------------------------------------------------------------------
// Eq. 4 and its peers. A kernel is a value: w(s, h) = α_d f(s), zero for s ≥ support.
//   cubic       (Eq. 4)  f = 2/3 − s² + s³/2 (s < 1), (2 − s)³/6 (1 ≤ s < 2);
//                        α_d = 1/h, 15/(7π h²), 3/(2π h³)
//   quintic  (Schoenberg) f = (3 − s)₊⁵ − 6(2 − s)₊⁵ + 15(1 − s)₊⁵;
//                        α_d = 1/(120h), 7/(478π h²), 1/(120π h³)
//   wendland_c2           f = (1 − s/2)₊³(1.5s + 1) in 1D, (1 − s/2)₊⁴(2s + 1) in 2D/3D;
//                        α_d = 5/(8h), 7/(4π h²), 21/(16π h³)
// (a)₊ = max(a, 0). Swapping the kernel of every estimate is one argument of Particles.
struct Kernel {
  const char* name;
  double support;                   // κ in units of h (w = 0 for s ≥ κ)
  double (*f)(double s, int d);     // the shape, f(s)
  double (*f_s)(double s, int d);   // df/ds
  double (*f_ss)(double s, int d);  // d²f/ds²
  double alpha_h[3];                // α_d · h^d for d = 1, 2, 3

  double alpha(int d, double h) const;                  // α_d
  double w(double s, double h, int d = 1) const;        // α_d f(s)
  double dw_ds(double s, double h, int d = 1) const;    // α_d f'(s)
  double d2w_ds2(double s, double h, int d = 1) const;  // α_d f''(s)
};
extern const Kernel cubic, quintic, wendland_c2;
const std::vector<const Kernel*>& kernels();          // every kernel above: the tests loop over it
const Kernel& kernel_named(const std::string& name);  // throws naming the known names

// ---------------------------------------------------------------------------------------
// Particles: positions, cells Δx_J (Eq. 3's Δv_J in 1D), one smoothing length h, a kernel.
// The constructor throws naming the bad value: fewer than two particles, a non-finite
// position, positions not strictly increasing, h ≤ 0 or non-finite.
struct Particles {
  Vec x;     // positions x_J, strictly increasing
  Vec dx;    // cells Δx_J; they tile [x_1, x_N] exactly
  double h;  // smoothing length
  Kernel K;  // the kernel of every sum (Eq. 4's cubic spline unless chosen otherwise)

  Particles(Vec positions, double h, const Kernel& K = cubic);
  std::size_t size() const { return x.size(); }
  double support() const { return K.support * h; }  // radius of the support, e.g. 2h
  // The particles J with |x_J − x0| < support, as the index range [first, last) of the
  // sorted x: the paper's sums run over all J, but only these contribute.
  std::pair<std::size_t, std::size_t> near(double x0) const;
  std::pair<std::size_t, std::size_t> neighbours(std::size_t I) const;  // near(x_I), from I out
  double w(double x0, std::size_t J) const;            // w(x0 − x_J)
  double dw_dx(std::size_t I, std::size_t J) const;    // ∂w_IJ/∂x   (Eq. 7)
  double d2w_dx2(std::size_t I, std::size_t J) const;  // ∂²w_IJ/∂x²
};

double mean_spacing(const Vec& x);  // Δx = (x_N − x_1)/(N − 1): h is given as h/Δx of this

// Layouts on [a, b] with n points, both ends included.
Vec uniform_layout(double a, double b, std::size_t n);
// Each interior point moved by up to ±jitter·Δx (0 ≤ jitter < 0.5 keeps the order),
// reproducibly from seed; the ends stay at a and b.
Vec jittered_layout(double a, double b, std::size_t n, double jitter, unsigned seed);

// ---------------------------------------------------------------------------------------
// Fitted values at any point x0 (not only at particles).
// Eq. 3: u^h(x0) = Σ_J u_J w(x0 − x_J) Δx_J
double sph_value(const Particles& P, const Vec& u, double x0);
// Eq. 5: u^h(x0) = Σ_J u_J w(x0 − x_J) Δx_J / Σ_J w(x0 − x_J) Δx_J
double cspm_value(const Particles& P, const Vec& u, double x0);

// ---------------------------------------------------------------------------------------
// Derivatives at the particles, as linear operators. In 1D a particle's neighbours are
// contiguous in the sorted x, so row I is a first column and `width` coefficients:
//   out_I = Σ_k c[I·width + k] u[first[I] + k]  +  bL_I gL + bR_I gR,
// rows with fewer neighbours padded with zeros. The affine part carries boundary data
// (a prescribed value or slope at the left / right end); only rows next to an end have it:
// bL[I] for I < bL.size(), and bR[k] for row rows() − 1 − k (k < bR.size()).
struct Operator {
  std::size_t width = 0;
  std::vector<std::size_t> first;
  Vec c;
  Vec bL, bR;

  Operator() = default;
  Operator(std::vector<std::size_t> first, std::size_t width);  // all coefficients zero
  std::size_t rows() const { return first.size(); }
  double& at(std::size_t I, std::size_t J);  // c_IJ; J must lie in row I's window
  Vec apply(const Vec& u, double gL = 0, double gR = 0) const;             // D u, checks u
  void apply(const Vec& u, Vec& out, double gL = 0, double gR = 0) const;  // out = D u
  // out += a·D u
  void apply_add(const Vec& u, Vec& out, double a, double gL = 0, double gR = 0) const;
  Operator& scale(double s);  // every coefficient and boundary weight times s
};
// One row of an operator on P for each particle, wide enough for the neighbours of any.
Operator neighbour_operator(const Particles& P);

Operator sph_dx(const Particles& P);   // Eq. 6
Operator cspm_dx(const Particles& P);  // Eq. 10

// Which symmetric weight Eq. 12 uses (docs/paper.md): |∂w/∂x| reproduces the paper's
// Fig. 3, including its exact zeros at the two ends; w is the other choice.
enum class Weight {
  absgrad,  // |∂w_IJ/∂x| (default, the paper's)
  kernel    // w_IJ
};
// How an end particle's second derivative is closed in Eq. 12.
enum class End {
  free,  // Eq. 10's u_x,I enters Eq. 12 (one-sided sums at an end)
  slope  // the prescribed slope (boundary datum gL or gR) enters Eq. 12 as (∂u/∂x)_I (Eq. 17)
};
Operator sph_dxx(const Particles& P);  // Eq. 11
Operator cspm_dxx(const Particles& P, Weight weight = Weight::absgrad, End left = End::free,
                  End right = End::free);  // Eq. 12 (Eq. 17)

// ---------------------------------------------------------------------------------------
// The remedies of Sec. 4 for the ends, and the reference the paper compares with.
// Virtual points: k extra points beyond each end, continuing the end spacing (u must be
// known there).
Vec with_virtual(const Vec& x, std::size_t k);
// Finer spacing near the ends: x = a + (b − a)[(1 − β)ξ + β(1 − cos πξ)/2], ξ uniform
// in [0, 1]; as n grows the end spacing tends to (1 − β) times the mean spacing and the
// middle one to (1 − β + βπ/2) times it.
Vec graded_layout(double a, double b, std::size_t n, double beta = 0.5);
// Reference [3] of the paper (Zhang & Batra's MSPH): Eq. 8 weighted with ∂w/∂x and with w
// gives two equations for u_x,I and u_xx,I; solving them exactly reproduces any quadratic.
std::pair<Operator, Operator> msph_dx_dxx(const Particles& P);

// ---------------------------------------------------------------------------------------
// Ghost (mirror) particles for the dynamic scenes. mirrored(x, kL, kR) puts the images
// 2x_1 − x_{1+m} and 2x_N − x_{N−m} (m = 1..k) beyond the ends; an operator built on that
// extended layout is folded back onto the N real particles: a ghost reads its mirror's value,
//   odd  reflection about a prescribed value g: u_ghost = 2g − u_mirror (g is gL or gR),
//   even reflection (zero slope):              u_ghost = u_mirror.
enum class Reflect { odd, even };
std::size_t ghosts_needed(const Vec& x, double support, bool left);  // support ≤ x_N − x_1
Vec mirrored(const Vec& x, std::size_t kL, std::size_t kR);
Operator fold_ghosts(Operator D_ext, std::size_t kL, std::size_t kR, Reflect left, Reflect right);
// An estimate (any builder above, or one of a scene's own) on the layout x, with mirror
// particles at both ends folded in: what a scene with ghost boundaries needs in one call.
using Builder = std::function<Operator(const Particles&)>;
Operator assemble(const Builder& build, const Vec& x, double h, const Kernel& K, Reflect left,
                  Reflect right);

// ---------------------------------------------------------------------------------------
// Explicit time updates for two fields, ṗ = P(t, q), q̇ = Q(t, p) (the bar of Eq. 13: p = v,
// q = σ), given in place as a kick p += a·P(t, q) and a drift q += a·Q(t, p) (one pass each, no
// rate arrays); fix_p / fix_q impose the prescribed values at time t.
//   euler      — forward Euler, 1st order; its stability region misses the imaginary axis,
//                so it grows on an undamped wave for every Δt; fine for heat below its limit.
//   symplectic — semi-implicit Euler (p first, then q with the new p), 1st order; bounded on
//                a wave while Δt·ω_max < 2.
//   leapfrog   — kick–drift–kick (Störmer–Verlet): half kick, drift, half kick; 2nd order,
//                the same limit Δt·ω_max < 2.
//   heun       — one field only (below): Euler's step, then the mean of the two rates; 2nd order.
enum class Integrator { euler, symplectic, leapfrog, heun };
struct TwoFields {
  std::function<void(double t, const Vec& q, double a, Vec& p)> kick;   // p += a·P(t, q)
  std::function<void(double t, const Vec& p, double a, Vec& q)> drift;  // q += a·Q(t, p)
  std::function<void(double t, Vec& p)> fix_p = [](double, Vec&) {};
  std::function<void(double t, Vec& q)> fix_q = [](double, Vec&) {};
};
void step(Integrator method, const TwoFields& S, double t, double dt, Vec& p, Vec& q);
// `steps` steps from t0, calling level(n, t, p, q) at every level n = 0..steps (t = t0 + nΔt;
// false stops there; returns the last level). Leapfrog's closing half kick and the next step's
// opening one are done as one kick (the staggered form, as a hand-written loop does), so at a
// level n ≥ 1 its p is p^{n−1/2}, half a kick behind: p^n is the mean of p^{n−1/2} and the
// next level's p^{n+1/2}. The last half kick comes after the last level (not after a stop).
std::size_t march(
    Integrator method, const TwoFields& S, double t0, double dt, std::size_t steps, Vec& p, Vec& q,
    const std::function<bool(std::size_t n, double t, const Vec& p, const Vec& q)>& level);

// One field, u̇ = F(t, u) (heat, Eq. 16). euler and symplectic are both forward Euler here
// (there is no second field to update first); stable while Δt·|λ_max| ≤ 2 for real λ ≤ 0.
// leapfrog is the two-step u^{n+1} = u^{n−1} + 2Δt F(u^n) (Richardson's scheme): its stability
// region is a piece of the imaginary axis only, so it grows on diffusion for every Δt.
// heun is u* = u + Δt F(u), u^{n+1} = u + ½Δt (F(u) + F(u*)) (explicit trapezoidal rule):
// Euler's stable interval Δt·|λ| ≤ 2 on real λ ≤ 0, but an error O(Δt²), not O(Δt).
// u_prev holds u^{n−1}; pass it empty on the first step (which then takes an Euler step).
struct OneField {
  std::function<void(double t, const Vec& u, Vec& u_dot)> F;
  std::function<void(double t, Vec& u)> fix = [](double, Vec&) {};
};
void step(Integrator method, const OneField& S, double t, double dt, Vec& u, Vec& u_prev);

}  // namespace sph
