// dense_eigen.cpp — every eigenvalue of a small dense real matrix (dense_eigen.hpp).
//
// The textbook method, in three steps (Golub and Van Loan, Matrix Computations, §7.4–7.5):
//   0. Balancing (Parlett and Reinsch): a diagonal similarity D⁻¹ A D, D of powers of 2 (exact
//      in floating point), that makes each row and its column of about the same norm. The
//      backward error below is ε times the norm of the balanced matrix, which can be far
//      smaller: an operator whose blocks differ by 10¹⁵ (the bar's σ rows E/Δx, v rows 1/(ρΔx))
//      loses every digit of its eigenvalues unbalanced.
//   1. Householder reflections P_k = I − 2 u uᵀ/uᵀu bring A to upper Hessenberg form
//      H = Qᵀ A Q (zero below the first subdiagonal), the same eigenvalues; O(m³).
//   2. Francis's double-shift QR iteration on H: each step is an implicit QR step with the two
//      eigenvalues of the trailing 2 × 2 block as shifts, so complex pairs are found in real
//      arithmetic; a subdiagonal entry below ε times its neighbours is set to zero, which splits
//      off one eigenvalue (a 1 × 1 block) or a pair (2 × 2) at the bottom. About 10 m³ in all.
// Accuracy: backward stable, each eigenvalue that of a matrix within a few ε·‖A‖ of A; an
// isolated eigenvalue is then accurate to about ε·‖A‖ times its condition number (a defective
// one, of a Jordan block of size k, only to (ε·‖A‖)^(1/k)). tests/test_eigen.cpp checks it on
// matrices whose spectrum is known by hand.
#include "examples/support/dense_eigen.hpp"

#include <algorithm>
#include <cmath>
#include <complex>
#include <cstddef>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

namespace eigen {
namespace {

// The m × m matrix being reduced, stored by rows: a(i, j) = A[i·m + j].
struct Dense {
  std::vector<double> A;
  std::size_t m;
  double& operator()(std::size_t i, std::size_t j) { return A[i * m + j]; }
};

// 0. Balancing: row i times 1/f and column i times f, f a power of 2 chosen so that the two
//    off-diagonal sums, c·f and r/f, are within a factor 2 of each other; kept when it lowers
//    their total by 5 %, and swept again until no row changes.
void balance(Dense& a) {
  const std::size_t m = a.m;
  for (bool changed = true; changed;) {
    changed = false;
    for (std::size_t i = 0; i < m; ++i) {
      double c = 0, r = 0;
      for (std::size_t j = 0; j < m; ++j)
        if (j != i) {
          c += std::abs(a(j, i));
          r += std::abs(a(i, j));
        }
      if (c == 0 || r == 0) continue;
      const double total = c + r;
      double f = 1, cf2 = c;  // cf2 = c·f², compared with r
      while (cf2 < r / 2) {
        f *= 2;
        cf2 *= 4;
      }
      while (cf2 > r * 2) {
        f /= 2;
        cf2 /= 4;
      }
      if ((cf2 + r) / f < 0.95 * total) {  // c·f + r/f
        changed = true;
        for (std::size_t j = 0; j < m; ++j) a(i, j) /= f;
        for (std::size_t j = 0; j < m; ++j) a(j, i) *= f;
      }
    }
  }
}

// 1. Hessenberg form: for each column k the reflection P = I − 2 u uᵀ/uᵀu that zeroes a(k+2.., k).
void reduce_to_hessenberg(Dense& a) {
  const std::size_t m = a.m;
  std::vector<double> u(m);
  for (std::size_t k = 0; k + 2 < m; ++k) {
    double norm = 0;
    for (std::size_t i = k + 1; i < m; ++i) norm += a(i, k) * a(i, k);
    norm = std::sqrt(norm);
    if (norm == 0) continue;
    const double alpha = a(k + 1, k) > 0 ? -norm : norm;  // the sign that avoids cancellation
    for (std::size_t i = k + 1; i < m; ++i) u[i] = a(i, k);
    u[k + 1] -= alpha;  // u = x − α e_1, P x = α e_1
    double uu = 0;
    for (std::size_t i = k + 1; i < m; ++i) uu += u[i] * u[i];
    if (uu == 0) continue;
    for (std::size_t j = 0; j < m; ++j) {  // A ← P A: rows k+1..m−1
      double s = 0;
      for (std::size_t i = k + 1; i < m; ++i) s += u[i] * a(i, j);
      s *= 2 / uu;
      for (std::size_t i = k + 1; i < m; ++i) a(i, j) -= s * u[i];
    }
    for (std::size_t i = 0; i < m; ++i) {  // A ← A P: columns k+1..m−1
      double s = 0;
      for (std::size_t j = k + 1; j < m; ++j) s += a(i, j) * u[j];
      s *= 2 / uu;
      for (std::size_t j = k + 1; j < m; ++j) a(i, j) -= s * u[j];
    }
    for (std::size_t i = k + 2; i < m; ++i) a(i, k) = 0;  // zero by construction (round-off)
  }
}

// 2a. Deflation: the first row l of the active block that ends at row n, the largest l ≤ n whose
//     subdiagonal entry is negligible (set to zero: it splits the block at l), or 0.
long split_row(Dense& a, long n, double norm, double eps) {
  long l;
  for (l = n; l > 0; --l) {
    double s = std::abs(a(l - 1, l - 1)) + std::abs(a(l, l));
    if (s == 0) s = norm;
    if (std::abs(a(l, l - 1)) <= eps * s) {
      a(l, l - 1) = 0;
      break;
    }
  }
  return l;
}

// 2b. The pair split off at the bottom: the eigenvalues of the trailing 2 × 2 block, diagonal
//     y, x and w the product of its off-diagonal entries, plus the shifts taken out so far.
void trailing_pair(double x, double y, double w, double shift, Complex& first, Complex& second) {
  const double p = 0.5 * (y - x), q = p * p + w, z = std::sqrt(std::abs(q));
  x += shift;
  if (q >= 0) {  // real: the root of larger modulus first, the other from the product
    const double zz = p + (p >= 0 ? z : -z);
    first = second = x + zz;
    if (zz != 0) second = x - w / zz;
  } else {
    first = Complex(x + p, z);
    second = Complex(x + p, -z);
  }
}

// 2c. One double-shift QR step on the block l..n, the shifts s1, s2 the eigenvalues of its
//     trailing 2 × 2 block (diagonal y, x; w the product of its off-diagonal entries; or an
//     exceptional shift's x, y, w).
void francis_step(Dense& a, long l, long n, double x, double y, double w, double eps) {
  // The first column of (H − s1)(H − s2), from the row mm where the step can start (two small
  // subdiagonal entries in a row make it decouple there).
  long mm;
  double p = 0, q = 0, r = 0, z = 0;
  for (mm = n - 2; mm >= l; --mm) {
    z = a(mm, mm);
    r = x - z;
    const double s0 = y - z;
    p = (r * s0 - w) / a(mm + 1, mm) + a(mm, mm + 1);
    q = a(mm + 1, mm + 1) - z - r - s0;
    r = a(mm + 2, mm + 1);
    const double s = std::abs(p) + std::abs(q) + std::abs(r);
    p /= s;
    q /= s;
    r /= s;
    if (mm == l) break;
    const double u1 = std::abs(a(mm, mm - 1)) * (std::abs(q) + std::abs(r));
    const double v1 = std::abs(p) * (std::abs(a(mm - 1, mm - 1)) + std::abs(z) + std::abs(a(mm + 1, mm + 1)));
    if (u1 <= eps * v1) break;
  }
  for (long i = mm + 2; i <= n; ++i) {
    a(i, i - 2) = 0;
    if (i != mm + 2) a(i, i - 3) = 0;
  }
  // Chase the bulge: a 3 × 3 Householder reflection at each k from mm to n − 1.
  for (long k = mm; k <= n - 1; ++k) {
    if (k != mm) {
      p = a(k, k - 1);
      q = a(k + 1, k - 1);
      r = k + 1 != n ? a(k + 2, k - 1) : 0;
      x = std::abs(p) + std::abs(q) + std::abs(r);
      if (x != 0) {
        p /= x;
        q /= x;
        r /= x;
      }
    }
    const double s = (p >= 0 ? 1 : -1) * std::sqrt(p * p + q * q + r * r);
    if (s == 0) continue;
    if (k == mm) {
      if (l != mm) a(k, k - 1) = -a(k, k - 1);
    } else {
      a(k, k - 1) = -s * x;
    }
    p += s;
    x = p / s;
    y = q / s;
    z = r / s;
    q /= p;
    r /= p;
    for (long j = k; j <= n; ++j) {  // rows k, k+1, k+2
      p = a(k, j) + q * a(k + 1, j);
      if (k + 1 != n) {
        p += r * a(k + 2, j);
        a(k + 2, j) -= p * z;
      }
      a(k + 1, j) -= p * y;
      a(k, j) -= p * x;
    }
    for (long i = l; i <= std::min(n, k + 3); ++i) {  // columns k, k+1, k+2
      p = x * a(i, k) + y * a(i, k + 1);
      if (k + 1 != n) {
        p += z * a(i, k + 2);
        a(i, k + 2) -= p * r;
      }
      a(i, k + 1) -= p * q;
      a(i, k) -= p;
    }
  }
}

// 2. Francis's double-shift QR on rows/columns l..n (the active block), deflating at the bottom
//    (2a) one eigenvalue or a pair (2b), else a step (2c) on the block: the eigenvalues of H.
std::vector<Complex> hessenberg_qr(Dense& a) {
  const std::size_t m = a.m;
  std::vector<Complex> lambda(m);
  const double eps = 2.220446049250313e-16;
  double norm = 0;
  for (std::size_t i = 0; i < m; ++i)
    for (std::size_t j = i > 0 ? i - 1 : 0; j < m; ++j) norm += std::abs(a(i, j));
  long n = long(m) - 1;  // the last row of the active block
  double shift = 0;      // the exceptional shifts accumulated (subtracted from the diagonal)
  while (n >= 0) {
    int its = 0;
    long l;
    do {
      l = split_row(a, n, norm, eps);
      double x = a(n, n);
      if (l == n) {  // one eigenvalue
        lambda[n] = x + shift;
        --n;
      } else {
        double y = a(n - 1, n - 1), w = a(n, n - 1) * a(n - 1, n);
        if (l == n - 1) {  // a pair
          trailing_pair(x, y, w, shift, lambda[n - 1], lambda[n]);
          n -= 2;
        } else {  // a double-shift QR step on the block l..n
          if (its == 60) throw no_convergence("eigen::eigenvalues: the QR iteration did not converge");
          if (its == 10 || its == 20) {  // an exceptional shift, to break a cycle
            shift += x;
            for (long i = 0; i <= n; ++i) a(i, i) -= x;
            const double s = std::abs(a(n, n - 1)) + std::abs(a(n - 1, n - 2));
            y = x = 0.75 * s;
            w = -0.4375 * s * s;
          }
          ++its;
          francis_step(a, l, n, x, y, w, eps);
        }
      }
    } while (n >= 0 && l + 1 < n);
  }
  return lambda;
}

}  // namespace

std::vector<Complex> eigenvalues(std::vector<double> A, std::size_t m) {
  if (A.size() != m * m) throw std::invalid_argument("eigen::eigenvalues: A has " + std::to_string(A.size()) + " entries, not m*m");
  Dense a{std::move(A), m};
  balance(a);
  reduce_to_hessenberg(a);
  return hessenberg_qr(a);
}

double max_real_part(const std::vector<double>& A, std::size_t m) {
  double best = -INFINITY;
  for (const Complex& z : eigenvalues(A, m)) best = std::max(best, z.real());
  return best;
}

}  // namespace eigen
