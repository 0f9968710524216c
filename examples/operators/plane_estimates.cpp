// plane_estimates.cpp — the estimates of plane.hpp at the particles: the 2D forms of Eqs. 3, 5,
// 6, 10 and 11, the corrected Laplacian (MSPH in 2D) and the symmetric pair Laplacian. Each
// builds one row per particle I over its neighbours J (plane::Cloud::near, I itself included).
#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>
#include <stdexcept>

#include "plane.hpp"

namespace plane {

namespace {

[[noreturn]] void fail(const std::string& what) { throw std::invalid_argument("plane: " + what); }

// One neighbour J of I, seen from I: r_IJ = x_J − x_I, r = |r_IJ|, and the kernel there.
struct Pair {
  std::size_t k;      // its slot in row I (Sparse::c[k])
  std::size_t J;
  double rx, ry, r;   // r_IJ and its length
  double w;           // w_IJ = α_2 f(s)
  double wx, wy;      // ∇w_IJ = (r_IJ/r)(1/h) dw/ds   (zero at J = I)
  double dw_dr;       // (1/h) dw/ds
  double V;           // ΔV_J
};
template <class F>
void each_pair(const Cloud& C, std::size_t I, F f) {
  for (std::size_t k = C.near.first[I]; k < C.near.first[I + 1]; ++k) {
    const std::size_t J = C.near.J[k];
    Pair p{k, J, C.x[J] - C.x[I], C.y[J] - C.y[I], 0, 0, 0, 0, 0, C.V[J]};
    p.r = std::hypot(p.rx, p.ry);
    const double s = p.r / C.h;
    p.w = C.K.w(s, C.h, 2);
    p.dw_dr = C.K.dw_ds(s, C.h, 2) / C.h;
    if (p.r > 0) {
      p.wx = p.rx / p.r * p.dw_dr;
      p.wy = p.ry / p.r * p.dw_dr;
    }
    f(p);
  }
}
// The skeleton of an operator on C: one row per particle over its neighbours, all zero.
Sparse skeleton(const Cloud& C) {
  Sparse D;
  D.first = C.near.first;
  D.col = C.near.J;
  D.c.assign(D.col.size(), 0);
  D.b.assign(C.rows, 0);
  return D;
}
std::string at(const Cloud& C, std::size_t I) {
  std::ostringstream os;
  os.precision(6);
  os << "particle " << I << " (x = " << C.x[I] << ", y = " << C.y[I] << ")";
  return os.str();
}
// Row I as a difference form: the coefficient of u_I is minus the sum of the others', so that a
// constant gives exactly 0 whatever the sums are.
void close_row(Sparse& D, std::size_t I) {
  double sum = 0, *self = nullptr;
  for (std::size_t k = D.first[I]; k < D.first[I + 1]; ++k)
    if (D.col[k] == I) self = &D.c[k];
    else sum += D.c[k];
  *self = -sum;  // I is always among its own neighbours
}

// Solves the m × m system A z = e by Gaussian elimination with partial pivoting (A by rows), in
// the precision T of A; false when a pivot falls below tol·max|A| (singular to that precision).
template <class T>
bool solve(std::vector<T> A, std::vector<T>& z, std::size_t m, double tol) {
  T big = 0;
  for (T v : A) big = std::max(big, std::abs(v));
  for (std::size_t c = 0; c < m; ++c) {
    std::size_t p = c;
    for (std::size_t i = c + 1; i < m; ++i)
      if (std::abs(A[i * m + c]) > std::abs(A[p * m + c])) p = i;
    if (!(std::abs(A[p * m + c]) > tol * big)) return false;
    for (std::size_t j = 0; j < m; ++j) std::swap(A[c * m + j], A[p * m + j]);
    std::swap(z[c], z[p]);
    for (std::size_t i = c + 1; i < m; ++i) {
      const T f = A[i * m + c] / A[c * m + c];
      for (std::size_t j = c; j < m; ++j) A[i * m + j] -= f * A[c * m + j];
      z[i] -= f * z[c];
    }
  }
  for (std::size_t c = m; c-- > 0;) {
    for (std::size_t j = c + 1; j < m; ++j) z[c] -= A[c * m + j] * z[j];
    z[c] /= A[c * m + c];
  }
  return true;
}

}  // namespace

// Eq. 3: u^h_I = Σ_J u_J w_IJ ΔV_J.
Sparse sph_value(const Cloud& C) {
  Sparse D = skeleton(C);
  for (std::size_t I = 0; I < C.rows; ++I) each_pair(C, I, [&](const Pair& p) { D.c[p.k] = p.w * p.V; });
  return D;
}

// Eq. 5: u^h_I = Σ_J u_J w_IJ ΔV_J / Σ_J w_IJ ΔV_J (exact for constants on any layout).
Sparse cspm_value(const Cloud& C) {
  Sparse D = sph_value(C);
  for (std::size_t I = 0; I < C.rows; ++I) {
    double sum = 0;
    for (std::size_t k = D.first[I]; k < D.first[I + 1]; ++k) sum += D.c[k];
    for (std::size_t k = D.first[I]; k < D.first[I + 1]; ++k) D.c[k] /= sum;
  }
  return D;
}

// Eq. 6: (u_,x, u_,y)_I ≈ −Σ_J u_J ∇w_IJ ΔV_J.
Gradient sph_grad(const Cloud& C) {
  Gradient G{skeleton(C), skeleton(C)};
  for (std::size_t I = 0; I < C.rows; ++I)
    each_pair(C, I, [&](const Pair& p) {
      G.x.c[p.k] = -p.wx * p.V;
      G.y.c[p.k] = -p.wy * p.V;
    });
  return G;
}

// Eq. 10 in 2D: Eq. 8 to the linear term, weighted with each component of ∇w_IJ and summed,
//   Σ_J (u_J − u_I) ∂_a w_IJ ΔV_J = Σ_b u_,b M_ab,   M_ab = Σ_J (r_IJ)_b ∂_a w_IJ ΔV_J,
// so ∇u_I = M⁻¹ (the sums on the left): exact for any linear u, at every particle, corners
// included, for the Taylor series of a linear u stops at its linear term.
Gradient cspm_grad(const Cloud& C) {
  Gradient G{skeleton(C), skeleton(C)};
  for (std::size_t I = 0; I < C.rows; ++I) {
    double Mxx = 0, Mxy = 0, Myx = 0, Myy = 0;  // M_ab, a the weight's component, b the distance's
    each_pair(C, I, [&](const Pair& p) {
      Mxx += p.rx * p.wx * p.V;
      Mxy += p.ry * p.wx * p.V;
      Myx += p.rx * p.wy * p.V;
      Myy += p.ry * p.wy * p.V;
    });
    const double det = Mxx * Myy - Mxy * Myx;
    if (!(std::abs(det) > 1e-12 * (std::abs(Mxx * Myy) + std::abs(Mxy * Myx))))
      fail("the CSPM gradient's 2x2 moment matrix is singular at " + at(C, I) + "; use a larger h");
    each_pair(C, I, [&](const Pair& p) {  // (u_,x, u_,y) = M⁻¹ (Σ (u_J − u_I) ∂_x w ΔV, Σ … ∂_y w ΔV)
      G.x.c[p.k] = (Myy * p.wx - Mxy * p.wy) * p.V / det;
      G.y.c[p.k] = (-Myx * p.wx + Mxx * p.wy) * p.V / det;
    });
    close_row(G.x, I);
    close_row(G.y, I);
  }
  return G;
}

// Eq. 11 in 2D: ∇²u_I ≈ Σ_J u_J ∇²w_IJ ΔV_J, with ∇²w = (1/h²)(d²w/ds² + (1/s) dw/ds) (the
// radial Laplacian in the plane); at s = 0, (1/s) dw/ds → d²w/ds² (dw/ds = 0 there), so 2 d²w/ds².
Sparse sph_lap(const Cloud& C) {
  Sparse D = skeleton(C);
  const double h2 = C.h * C.h;
  for (std::size_t I = 0; I < C.rows; ++I)
    each_pair(C, I, [&](const Pair& p) {
      const double s = p.r / C.h, f_ss = C.K.d2w_ds2(s, C.h, 2);
      D.c[p.k] = (s > 0 ? f_ss + C.K.dw_ds(s, C.h, 2) / s : 2 * f_ss) / h2 * p.V;
    });
  return D;
}

// q(r) = (X, Y, X²/2, XY, Y²/2), X = x/h, Y = y/h: the quadratics a corrected Laplacian must
// be exact for, Σ_J c_J q_m(r_IJ) = ∇²q_m = (0, 0, 1/h², 0, 1/h²).
template <class T>  // double, or long double for a residual (exact_row)
void quadratics(const Pair& p, double h, T q[5]) {
  const T X = T(p.rx) / h, Y = T(p.ry) / h;
  q[0] = X; q[1] = Y; q[2] = X * X / 2; q[3] = X * Y; q[4] = Y * Y / 2;
}
// Row I of a Laplacian whose coefficients are c_J = s_J Σ_a z_a b_a(r_IJ) for five functions b
// and a weight s (basis(p, b) returns s): the z that make it exact for the quadratics solve
// M z = ∇²q, M_ma = Σ_J s_J b_a q_m. On a well-conditioned row the residual ∇²q − Σ_J c_J q is
// then within 2 ε of its terms Σ_J |c_J q_m|, and the row is kept as the solve made it (within
// 16 ε, the first rule, left quadratics small where the terms are large, 1e3 xy near an edge, 50
// times their round-off off; 2 ε costs no measurable time). A nearly
// singular M (a corner with five or six neighbours at h = 1.2 dx, J = 0.49) leaves it far above,
// and solving with M again cannot bring it down, for z's terms cancel in Σ_a z_a b_a (refined so,
// rows stayed up to 1.6e-4 off a quadratic on layouts no test had tried: findings-record.md, 10).
// So the c_J themselves are corrected, while needed (at most five times), by the least change
// Σ δc_J² that removes the residual: δc_J = Σ_m λ_m q_m(r_IJ) with G λ = residual, G = Σ_J q qᵀ,
// in long double (a 64-bit mantissa on x86; where it is double, as under valgrind, fewer rows
// reach round-off). The row's error on a quadratic is then the round-off of the sum Σ_J c_J u_J
// itself, a few ε Σ_J |c_J u_J|. False if M is singular.
constexpr double eps = std::numeric_limits<double>::epsilon();
using Wide = long double;
template <class Basis>
bool exact_row(const Cloud& C, std::size_t I, Sparse& D, Basis basis, double tol) {
  const double h = C.h, target[5] = {0, 0, 1 / (h * h), 0, 1 / (h * h)};
  std::vector<double> M(25, 0.0), z(target, target + 5);
  each_pair(C, I, [&](const Pair& p) {
    if (p.r == 0) return;
    double b[5], q[5];
    const double s_J = basis(p, b);
    quadratics(p, h, q);
    for (int a = 0; a < 5; ++a)
      for (int m = 0; m < 5; ++m) M[std::size_t(m * 5 + a)] += b[a] * q[m] * s_J;
  });
  if (!solve(M, z, 5, tol)) return false;
  std::vector<Wide> G, lambda;  // the correction's Gram matrix and multipliers (when needed)
  for (int pass = 0;; ++pass) {
    std::vector<Wide> r(target, target + 5);
    double r0[5] = {target[0], target[1], target[2], target[3], target[4]}, scale[5] = {0, 0, 0, 0, 0};
    each_pair(C, I, [&](const Pair& p) {
      if (p.r == 0) return;
      double b[5], q[5];
      quadratics(p, h, q);
      if (pass == 0) {  // the solve's row, and its residual in double (enough to tell it exact)
        double c = 0;
        const double s_J = basis(p, b);
        for (int a = 0; a < 5; ++a) c += z[std::size_t(a)] * b[a];
        D.c[p.k] = c * s_J;
        for (int m = 0; m < 5; ++m) r0[m] -= D.c[p.k] * q[m];
      } else {  // corrected by δc_J = Σ_m λ_m q_m, the residual in long double
        Wide qw[5], c = D.c[p.k];
        quadratics(p, h, qw);
        for (int m = 0; m < 5; ++m) c += lambda[std::size_t(m)] * qw[m];
        D.c[p.k] = double(c);
        for (int m = 0; m < 5; ++m) r[std::size_t(m)] -= D.c[p.k] * qw[m];
      }
      for (int m = 0; m < 5; ++m) scale[m] += std::abs(D.c[p.k] * q[m]);
    });
    if (pass == 0) r.assign(r0, r0 + 5);
    bool exact = true;
    for (int m = 0; m < 5; ++m) exact = exact && std::abs(r[std::size_t(m)]) <= 2 * eps * (scale[m] + std::abs(target[m]));
    if (exact || pass == 5) break;
    if (G.empty()) {
      G.assign(25, 0);
      each_pair(C, I, [&](const Pair& p) {
        Wide q[5];
        quadratics(p, h, q);
        for (int a = 0; a < 5; ++a)
          for (int m = 0; m < 5; ++m) G[std::size_t(m * 5 + a)] += q[a] * q[m];
      });
    }
    lambda = r;
    if (!solve(G, lambda, 5, 0)) break;  // (G is regular wherever M is)
  }
  return true;
}

// The least-norm row (the generalized moving least squares form): the c_J with the least
// Σ c_J²/ω_J, ω_J = w_IJ ΔV_J, exact for the quadratics: c_J = ω_J Σ_m λ_m q_m(r_IJ) with
// G λ = ∇²q, G = Σ_J ω_J q qᵀ the weighted Gram matrix of the quadratics, symmetric and
// positive definite whenever five neighbours do not lie on one conic through I.
bool least_norm_row(const Cloud& C, std::size_t I, Sparse& D) {
  const double h = C.h;
  return exact_row(C, I, D, [h](const Pair& p, double b[5]) { quadratics(p, h, b); return p.w * p.V; }, 1e-12);
}

// Above this sum |c_J| h^2 a row of the corrected Laplacian is rebuilt least-norm (below).
constexpr double max_gain = 100;

// The corrected Laplacian: MSPH (Zhang & Batra, the paper's reference [3]; sph::msph_dx_dxx is
// its 1D form) in 2D. Eq. 8 to the quadratic term,
//   u_J − u_I = r_x u_,x + r_y u_,y + ½ r_x² u_,xx + r_x r_y u_,xy + ½ r_y² u_,yy   (r = r_IJ),
// is weighted with five functions ψ: the two components of ∇w_IJ (the weights of Eq. 10, as in
// 1D) and w_IJ n_x², w_IJ n_x n_y, w_IJ n_y² (n = r/|r|; in 1D these three are w alone), and summed:
// five equations A D = Σ_J (u_J − u_I) ψ ΔV_J for the five derivatives D, solved together. Any
// quadratic satisfies them exactly, so the Laplacian D_xx + D_yy is exact for quadratics at every
// particle, corners included, on any layout where A is regular. Why not Chen and Beraun's order
// (Eq. 10's gradient first, then Eq. 12 with it): Eq. 10's gradient is exact only for linears, and
// where the neighbours lie on one side (an edge, a corner) its O(h) error enters Eq. 12 divided by
// h: the 1D ends' story (Eq. 12 is exactly 0 at a 1D end). Solved together, that error is not made.
// Scaled by h (distances r/h, derivatives h u_,x and h² u_,xx) so that A's entries are all O(1).
// Only the row of the Laplacian is needed: c_IJ = zᵀ ψ_J ΔV_J with Aᵀ z = (e_xx + e_yy)/h².
Sparse corrected_lap(const Cloud& C) {
  Sparse D = skeleton(C);
  const double h = C.h;
  const auto weights = [h](const Pair& p, double psi[5]) {  // ψ, and ΔV_J: c_J = ΔV_J Σ_a z_a ψ_a
    const double nx = p.rx / p.r, ny = p.ry / p.r;
    psi[0] = h * p.wx; psi[1] = h * p.wy;
    psi[2] = p.w * nx * nx; psi[3] = p.w * nx * ny; psi[4] = p.w * ny * ny;
    return p.V;
  };
  for (std::size_t I = 0; I < C.rows; ++I) {
    if (!exact_row(C, I, D, weights, 1e-10))
      fail("the corrected Laplacian's 5x5 system is singular at " + at(C, I) + " (too few neighbours); use a larger h");
    // A nearly singular system (the neighbours close to a conic through I: a graded lattice's
    // corner, a jittered one at h = 1.2 dx) gives coefficients thousands of times the lattice's
    // (sum |c| h^2 about 12 there), and the round-off of the sum they weigh, eps sum |c| |u_J|,
    // then swamps the estimate. Such a row takes the least-norm coefficients over the same
    // neighbours instead when their sum is less than half (4.4e6 down to 14 at jitter 0.45,
    // seed 1234); where the system has as many neighbours as unknowns the two are the same row,
    // and it stays.
    const auto row_sum = [&] {  // (the diagonal is still 0: close_row sets it below)
      double sum = 0;
      for (std::size_t k = C.near.first[I]; k < C.near.first[I + 1]; ++k) sum += std::abs(D.c[k]);
      return sum;
    };
    const double gain = row_sum();
    if (gain * h * h > max_gain) {
      const std::vector<double> kept(D.c.begin() + long(C.near.first[I]), D.c.begin() + long(C.near.first[I + 1]));
      if (!(least_norm_row(C, I, D) && row_sum() < gain / 2))
        std::copy(kept.begin(), kept.end(), D.c.begin() + long(C.near.first[I]));
    }
    close_row(D, I);
  }
  return D;
}

// Brookshaw's (and Cleary and Monaghan's) pair Laplacian, what SPH codes use for conduction:
//   ∇²u_I ≈ 2 Σ_J (u_J − u_I) F_IJ ΔV_J,   F_IJ = −(1/r)(1/h) dw/ds ≥ 0,
// the continuum limit of which is ∇²u (∫ r² F dA = 2 ∫ w dA = 2). Each pair exchanges
// along its line in proportion to u_J − u_I with a symmetric F: on the unknowns the operator is
// (symmetric negative semi-definite)·diag(ΔV), so its eigenvalues are real and ≤ 0 on any layout:
// stable by construction. But its sums are those of a lattice only on a lattice: off it a
// quadratic's Laplacian is wrong by O(1) (tests/test_plane.cpp), consistent or stable, not both.
Sparse pair_lap(const Cloud& C) {
  Sparse D = skeleton(C);
  for (std::size_t I = 0; I < C.rows; ++I) {
    each_pair(C, I, [&](const Pair& p) {
      if (p.r > 0) D.c[p.k] = -2 * p.dw_dr / p.r * p.V;
    });
    close_row(D, I);
  }
  return D;
}

// Every row least-norm (least_norm_row above): exact for quadratics like the corrected form, and
// on disordered layouts far more rarely with a growing mode (34 of 1,455 layouts against 153:
// finding 10), though not never.
Sparse least_norm_lap(const Cloud& C) {
  Sparse D = skeleton(C);
  for (std::size_t I = 0; I < C.rows; ++I) {
    if (!least_norm_row(C, I, D))
      fail("the least-norm Laplacian's 5x5 system is singular at " + at(C, I) + " (too few neighbours); use a larger h");
    close_row(D, I);
  }
  return D;
}

const std::vector<std::string>& laplacian_names() {
  static const std::vector<std::string> names = {"corrected", "least_norm", "pair", "sph"};
  return names;
}
Sparse laplacian(const Cloud& C, const std::string& method) {
  if (method == "corrected") return corrected_lap(C);
  if (method == "least_norm") return least_norm_lap(C);
  if (method == "pair") return pair_lap(C);
  if (method == "sph") return sph_lap(C);
  fail("unknown Laplacian '" + method + "' (known: corrected, least_norm, pair, sph)");
}

}  // namespace plane
