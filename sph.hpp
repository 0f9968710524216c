// sph.hpp — SPH and its corrective form CSPM in one dimension, written to be read beside
// Ostadhossein & Mohammadi, "Improving the meshless SPH method for solving dynamic systems"
// (../shared/paper/PAPER.md). Equation numbers below are the paper's.
//
// Promise: a short, dependency-free reference. Every estimate of the paper is one function
// that states its formula above the code; nothing is tuned for speed beyond using only the
// neighbours inside the support and building each linear operator once.
// Leaves out: particles that move, 2D/3D sums (only the kernel's 2D/3D normalisation is
// here), variable h, and everything a scene owns (its parameters, its exact solution).
//
// Conventions (PAPER.md, "Conventions this project fixes"):
//   support of the kernel = 2h; s = |x_I − x_J| / h;
//   ∂w_IJ/∂x  = d/dx w(x_I − x) at x = x_J = sign(x_J − x_I) · (1/h) · dw/ds  (antisymmetric);
//   ∂²w_IJ/∂x² = (1/h²) · d²w/ds²                                             (symmetric);
//   cells Δx_J = (x_{J+1} − x_{J−1})/2 inside, half cells at the two ends.
#pragma once
#include <cstddef>
#include <functional>
#include <stdexcept>
#include <utility>
#include <vector>

namespace sph {

using Vec = std::vector<double>;

// ---------------------------------------------------------------------------------------
// Eq. 4: the cubic spline, w(s, h) = α_d · f(s) with
//   f = 2/3 − s² + s³/2 (0 ≤ s < 1),  (2 − s)³/6 (1 ≤ s ≤ 2),  0 (s > 2);
//   α_d = 1/h (d = 1), 15/(7π h²) (d = 2), 3/(2π h³) (d = 3).
double alpha_d(int d, double h);
double w(double s, double h, int d = 1);        // α_d f(s)
double dw_ds(double s, double h, int d = 1);    // α_d f'(s)
double d2w_ds2(double s, double h, int d = 1);  // α_d f''(s)
double dw_dx(double x_I, double x_J, double h);    // ∂w_IJ/∂x   (1D, Eq. 7)
double d2w_dx2(double x_I, double x_J, double h);  // ∂²w_IJ/∂x² (1D)

// ---------------------------------------------------------------------------------------
// Particles: positions, cells Δx_J (Eq. 3's Δv_J in 1D) and one smoothing length h.
// The constructor checks its input and throws std::invalid_argument naming the bad value:
// fewer than two particles, a non-finite position, positions not strictly increasing,
// h ≤ 0 or non-finite.
struct Particles {
  Vec x;     // positions x_J, strictly increasing
  Vec dx;    // cells Δx_J; they tile [x_1, x_N] exactly
  double h;  // smoothing length; support 2h

  Particles(Vec positions, double h);
  std::size_t size() const { return x.size(); }
  // The particles J with |x_J − x0| < 2h, as the index range [first, last) of the sorted x:
  // the paper's sums run over all J, but only these contribute (O(neighbours), not O(N)).
  std::pair<std::size_t, std::size_t> near(double x0) const;
};

double mean_spacing(const Vec& x);  // Δx = (x_N − x_1)/(N − 1): h is given as h/Δx of this

// Layouts on [a, b] with n points, both ends included.
Vec uniform_layout(double a, double b, std::size_t n);
// The paper's "finer spacing near the boundary": x = a + (b − a)[(1 − β)ξ + β(1 − cos πξ)/2],
// ξ uniform in [0, 1]; as n grows the end spacing tends to (1 − β) times the mean spacing and
// the middle one to (1 − β + βπ/2) times it (n = 21, β = 0.5: 0.56 and 1.28).
Vec graded_layout(double a, double b, std::size_t n, double beta = 0.5);
// Each interior point moved by up to ±jitter·Δx (0 ≤ jitter < 0.5 keeps the order),
// reproducibly from seed; the ends stay at a and b.
Vec jittered_layout(double a, double b, std::size_t n, double jitter, unsigned seed);
// The paper's "virtual points": k extra points beyond each end, continuing the end spacing.
Vec with_virtual(const Vec& x, std::size_t k);

// ---------------------------------------------------------------------------------------
// Fitted values at any point x0 (not only at particles).
// Eq. 3: u^h(x0) = Σ_J u_J w(x0 − x_J) Δx_J
double sph_value(const Particles& P, const Vec& u, double x0);
// Eq. 5: u^h(x0) = Σ_J u_J w(x0 − x_J) Δx_J / Σ_J w(x0 − x_J) Δx_J
double cspm_value(const Particles& P, const Vec& u, double x0);

// ---------------------------------------------------------------------------------------
// Derivatives at the particles. Every estimate is linear in u, so each is built once as a
// sparse operator (row I: the coefficients of its neighbours' u_J) and applied to any u.
// An affine part carries boundary data: out_I = Σ_J c_IJ u_J + bL_I gL + bR_I gR.
struct Operator {
  std::vector<std::size_t> start;  // row I holds entries start[I] .. start[I+1]-1
  std::vector<std::size_t> col;    // J
  Vec c;                           // c_IJ
  Vec bL, bR;                      // weight of the left / right boundary datum (zeros: none)
  // Made by compress(): rows run_first .. run_last-1 are one stencil shifted,
  // out_I = Σ_k run_c[k] u_{I + run_from + k}, stored once (their CSR rows are empty).
  std::size_t run_first = 0, run_last = 0;
  long run_from = 0;
  Vec run_c;
  std::size_t rows() const { return start.size() - 1; }
};
Vec apply(const Operator& D, const Vec& u, double gL = 0, double gR = 0);  // checks u
void apply(const Operator& D, const Vec& u, Vec& out, double gL = 0, double gR = 0);  // no checks
// For speed on a uniform layout: there every interior row is the same stencil shifted (up
// to round-off: max(1e-12, 16εn) relative), so it is kept once and applied as a fixed-stencil loop,
// as cheap in memory traffic as finite differences. The longest such run of rows is
// compressed; the result differs from D's by round-off. Other layouts come back unchanged.
Operator compress(Operator D);

// Which symmetric weight Eq. 12 uses (PAPER.md): |∂w/∂x| reproduces the paper's Fig. 3,
// including its exact zeros at the two ends; w is the other choice.
enum class Weight {
  absgrad,  // |∂w_IJ/∂x| (default, the paper's)
  kernel    // w_IJ
};

// How an end particle's second derivative is closed in Eq. 12.
enum class End {
  free,  // Eq. 10's u_x,I enters Eq. 12 (one-sided sums at an end)
  slope  // the prescribed slope (boundary datum gL or gR) enters Eq. 12 as (∂u/∂x)_I (Eq. 17)
};

Operator sph_dx(const Particles& P);   // Eq. 6
Operator cspm_dx(const Particles& P);  // Eq. 10
Operator sph_dxx(const Particles& P);  // Eq. 11
Operator cspm_dxx(const Particles& P, Weight weight = Weight::absgrad,
                  End left = End::free, End right = End::free);  // Eq. 12
// Reference [3] of the paper (Zhang & Batra's MSPH): Eq. 8 weighted with ∂w/∂x and with w
// gives two equations for u_x,I and u_xx,I; solving them exactly reproduces any quadratic.
std::pair<Operator, Operator> msph_dx_dxx(const Particles& P);

// ---------------------------------------------------------------------------------------
// Ghost (mirror) particles for the dynamic scenes. mirrored(x, k) puts kL, kR mirror images
// 2x_1 − x_{1+m} and 2x_N − x_{N−m} (m = 1..k) beyond the ends; an operator built on that
// extended layout is folded back onto the N real particles: a ghost reads its mirror's value,
//   odd  reflection about a prescribed value g: u_ghost = 2g − u_mirror (g is gL or gR),
//   even reflection (zero slope):              u_ghost = u_mirror.
enum class Reflect { odd, even };
std::size_t ghosts_needed(const Vec& x, double h, bool left);  // mirrors that reach 2h; 2h ≤ x_N − x_1
Vec mirrored(const Vec& x, std::size_t kL, std::size_t kR);
Operator fold_ghosts(const Operator& D_ext, std::size_t kL, std::size_t kR,
                     Reflect left, Reflect right);

// ---------------------------------------------------------------------------------------
// Explicit time updates for a system split in two fields, ṗ = P(t, q), q̇ = Q(t, p)
// (the bar of Eq. 13: p = v, q = σ). fix_p / fix_q impose prescribed values at time t.
//   euler      — forward Euler, 1st order; its stability region misses the imaginary axis,
//                so it grows on an undamped wave for every Δt; fine for heat below its limit.
//   symplectic — semi-implicit Euler (p first, then q with the new p), 1st order; bounded on
//                a wave while Δt·ω_max ≤ 2.
//   leapfrog   — kick–drift–kick (Störmer–Verlet), 2nd order; the same limit Δt·ω_max ≤ 2.
//                Its closing half kick needs P(t + Δt, q), which is the next step's opening
//                P(t, q): pass p_rate to keep it between steps (first same as last), so a
//                step costs one P and one Q like symplectic Euler. p_rate must start empty
//                and be cleared whenever q or t changes outside step().
enum class Integrator { euler, symplectic, leapfrog };
struct TwoFields {
  std::function<void(double t, const Vec& q, Vec& p_dot)> P;
  std::function<void(double t, const Vec& p, Vec& q_dot)> Q;
  std::function<void(double t, Vec& p)> fix_p = [](double, Vec&) {};
  std::function<void(double t, Vec& q)> fix_q = [](double, Vec&) {};
};
void step(Integrator method, const TwoFields& S, double t, double dt, Vec& p, Vec& q);
void step(Integrator method, const TwoFields& S, double t, double dt, Vec& p, Vec& q, Vec& p_rate);

// One field, u̇ = F(t, u) (heat, Eq. 16). euler and symplectic are both forward Euler here
// (there is no second field to update first); stable while Δt·|λ_max| ≤ 2 for real λ ≤ 0.
// leapfrog is the two-step u^{n+1} = u^{n−1} + 2Δt F(u^n) (Richardson's scheme): its stability
// region is a piece of the imaginary axis only, so it grows on diffusion for every Δt.
// u_prev holds u^{n−1}; pass it empty on the first step (which then takes an Euler step).
struct OneField {
  std::function<void(double t, const Vec& u, Vec& u_dot)> F;
  std::function<void(double t, Vec& u)> fix = [](double, Vec&) {};
};
void step(Integrator method, const OneField& S, double t, double dt, Vec& u, Vec& u_prev);

// Spectral radius of a linear map A (n unknowns) by power iteration, with the growth over two
// iterations so that a complex pair of dominant eigenvalues does not stall it. It approaches
// ρ from below, slowly when the largest eigenvalues cluster (gap O(1/n²)): 0.03 % low for the
// bar at n = 501, up to 0.3 % for the rod at n = 41, with the default iterations. A Δt limit
// computed from it is therefore a slight over-estimate: keep a margin below it.
double spectral_radius(const std::function<void(const Vec& in, Vec& out)>& A, std::size_t n,
                       int iterations = 500);

}  // namespace sph
