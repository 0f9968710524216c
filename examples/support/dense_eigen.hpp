// dense_eigen.hpp — every eigenvalue of a small dense real matrix, for the stability map
// (examples/studies/stability.cpp): the largest growth rate max Re λ of a scene's operator without
// running it, so that a slow growth is seen however long a run would take to show it. The method
// (balancing, Householder to Hessenberg form, Francis's double-shift QR) and its accuracy are in
// dense_eigen.cpp, compiled once; tests/test_eigen.cpp checks it on matrices whose spectrum is
// known by hand.
#pragma once
#include <complex>
#include <cstddef>
#include <stdexcept>
#include <vector>

namespace eigen {

using Complex = std::complex<double>;

// What eigenvalues throws when the QR iteration does not converge: an error of its own, so that
// a caller can tell the solver's failure on one matrix from its own errors (the stability map
// then writes that row nan, with the reason, and goes on).
struct no_convergence : std::runtime_error {
  using std::runtime_error::runtime_error;
};

// The eigenvalues of the m × m matrix A, stored by rows (A[i·m + j]); in no particular order.
// Throws no_convergence if the QR iteration does not converge (60 iterations for one eigenvalue
// or pair, with exceptional shifts at 10 and 20): seen on the bar with the paper's ends at
// h/dx = 10, n = 201 (stability --map --n 201 --h-ratios 10), not at n = 21 to 101.
std::vector<Complex> eigenvalues(std::vector<double> A, std::size_t m);

// max Re λ over the eigenvalues of A (m × m, by rows).
double max_real_part(const std::vector<double>& A, std::size_t m);

}  // namespace eigen
