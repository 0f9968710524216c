// plane.hpp — SPH and CSPM on the square [0, L]²: the 2D face of sph.hpp, for the plate of
// examples/scenes/plate.hpp and the 2D Figs. 2 and 3 (examples/figures/plate_derivatives.cpp).
// The kernels are sph.hpp's own, through Kernel::w(s, h, 2) (α_2 of Eq. 4); nothing of the 1D
// core changes. docs/paper.md, "The equations in 2D", restates every formula below.
//
//   layouts (lattice, jittered, graded, scattered) and their volumes ΔV_J (Eq. 3's Δv_J)
//   → neighbours in O(N) (a cell list) → sparse operators → mirror particles at the edges
//   → the estimates: Eqs. 3, 5 (values), 6, 10 (gradients), 11, the corrected and the pair
//     Laplacians (in plane_estimates.cpp).
//
// Conventions (those of sph.hpp, in 2D):
//   r_IJ = x_J − x_I (a vector), r = |r_IJ|, s = r/h; the kernel is zero for s ≥ κ (its support);
//   ∇w_IJ = the gradient of w(x_I − x) at x = x_J = (r_IJ/r)·(1/h)·dw/ds   (antisymmetric);
//   ΔV_J = the particle's Voronoi cell clipped to the square. In 1D the cell (x_{J+1} − x_{J−1})/2
//   with half cells at the ends is exactly that; in 2D it is Δx_i·Δy_j on a lattice or graded
//   lattice (the product of the 1D cells: half cells on the edges, quarter cells at the corners),
//   and it is computed by clipping for jittered and scattered particles. The cells tile the
//   square exactly, so Σ_J ΔV_J = L² on every layout (tests/test_plane.cpp).
// Bad input throws std::invalid_argument naming the value.
#pragma once
#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <string>
#include <utility>
#include <vector>

#include "sph.hpp"

namespace plane {

using sph::Vec;
using Index = std::uint32_t;  // particle numbers: 4 bytes a neighbour (up to 4·10⁹ particles)

// ---------------------------------------------------------------------------------------
// The particles of the square [0, L]², with both ends of each side included as in 1D.
enum Edge : unsigned char { left = 1, right = 2, bottom = 4, top = 8 };  // x = 0, x = L, y = 0, y = L

struct Plate {
  double L = 1;  // the side [m or -]
  double dx = 0; // the mean spacing Δx = L/(n − 1), n the particles a side (scattered: N ≈ n²)
  Vec x, y, V;   // positions and volumes ΔV_J
  std::vector<unsigned char> edge;  // the edges particle J lies on (Edge bits; two at a corner)
  std::size_t size() const { return x.size(); }
};
bool corner(unsigned char e);  // on two edges

// Where the particles sit (--layout): the first three are n × n lattices, x fastest.
enum class Kind {
  lattice,   // the square lattice, spacing Δx = L/(n − 1)
  jittered,  // each lattice site moved by up to ±J·Δx in x and in y (seeded); edge particles
             // only along their edge, corners fixed
  graded,    // the 1D grading of sph::graded_layout (finer near both ends) in x and in y
  scattered  // no lattice: the edges at spacing Δx, inside a seeded Poisson-disk set
};
struct Layout {
  Kind kind = Kind::lattice;
  double jitter = 0.3;  // J, in [0, 0.5) (jittered)
  unsigned seed = 1;    // the same seed gives the same particles (jittered, scattered)
  double beta = 0.5;    // the grading β (graded)
  std::string describe() const;
};
Kind kind_named(const std::string& name);  // lattice | jittered | graded | scattered
Plate make_plate(double L, std::size_t n, const Layout& layout);

// ---------------------------------------------------------------------------------------
// Neighbours in O(N): bins of side ≥ the radius, so that every J with |x_J − x_I| < radius lies
// in I's bin or one of the eight around it.
class CellList {
 public:
  CellList(const Vec& x, const Vec& y, double radius);
  // Calls f(J) for every particle J in the 3 × 3 bins around (px, py): a superset of the near ones.
  template <class F>
  void around(double px, double py, F f) const {
    const long bx = bin(px, x0_, nx_), by = bin(py, y0_, ny_);
    for (long j = std::max(by - 1, 0L); j <= std::min(by + 1, long(ny_) - 1); ++j)
      for (long i = std::max(bx - 1, 0L); i <= std::min(bx + 1, long(nx_) - 1); ++i) {
        const std::size_t b = std::size_t(j) * nx_ + std::size_t(i);
        for (Index k = start_[b]; k < start_[b + 1]; ++k) f(order_[k]);
      }
  }

 private:
  double x0_, y0_, side_;
  std::size_t nx_, ny_;
  std::vector<Index> start_, order_;  // bin b holds order_[start_[b] .. start_[b + 1])
  long bin(double p, double p0, std::size_t n) const {
    const long b = long((p - p0) / side_);
    return std::min(std::max(b, 0L), long(n) - 1);
  }
};

// For each of the first `rows` particles, the particles J (of all) with |x_J − x_I| < radius,
// itself included, in increasing J: row I is J[first[I] .. first[I + 1]).
struct Neighbours {
  std::vector<std::size_t> first;
  std::vector<Index> J;
};
Neighbours neighbours(const Vec& x, const Vec& y, std::size_t rows, double radius);   // cell list
Neighbours brute_force(const Vec& x, const Vec& y, std::size_t rows, double radius);  // O(N²), tests

// ---------------------------------------------------------------------------------------
// A sparse operator: out_I = Σ_k c[k] u[col[k]] (k over row I) + b_I·g, the affine part carrying
// the one prescribed value g of the held edges (the mirrors' data; zero without mirrors).
struct Sparse {
  std::vector<std::size_t> first;  // row I is k in [first[I], first[I + 1])
  std::vector<Index> col;
  Vec c, b;
  std::size_t rows() const { return b.size(); }
  void apply(const Vec& u, Vec& out, double g = 0) const;  // out = D u + b g
  Vec apply(const Vec& u, double g = 0) const;
  Sparse& scale(double s);  // every coefficient and b times s
};
double gershgorin_bound(const Sparse& D);  // max_I Σ_k |c_k|: every eigenvalue lies within it

// ---------------------------------------------------------------------------------------
// The particles the sums run over: the plate's own (the first `rows`, the estimates' rows) and,
// after them, any mirror images, with their neighbours within the kernel's support.
struct Cloud {
  Vec x, y, V;
  double h;
  sph::Kernel K;
  std::size_t rows;
  Neighbours near;
  std::vector<Index> source;  // mirror k (number rows + k): the real particle it images
  std::vector<double> sign;   // its reflection σ = ±1 (the product of one sign per edge crossed)
  Cloud(const Plate& P, double h, const sph::Kernel& K);  // no mirrors (Figs. 2–3 in 2D)
  double support() const { return K.support * h; }
};

// Mirror particles (as sph::mirrored in 1D): every particle within the support of an edge, but
// not on it, imaged across it, and across both edges near a corner. A mirror reads its source's
// value, odd about g across a held edge (σ = −1: u_mirror = 2g − u_source, the Dirichlet edges of
// the plate) or even across an edge of zero normal slope (σ = +1: u_mirror = u_source); across
// two edges the signs multiply, for θ = u − g is then odd or even in each direction. A mirror has
// its source's volume; a particle on an edge, its own image, twice its clipped cell (four times
// at a corner): the cells of the extended cloud, whole as inside.
// odd_edges: the Edge bits of the held edges (all four for the plate (a), three for (b)).
Cloud with_mirrors(const Plate& P, double h, const sph::Kernel& K, unsigned odd_edges);
// An operator built on a cloud with mirrors, folded onto its rows: a mirror's coefficient c goes
// to its source as σc and to b as (1 − σ)c (u_mirror = σ u_source + (1 − σ) g).
Sparse fold(const Cloud& C, Sparse D);

// ---------------------------------------------------------------------------------------
// The estimates at the particles (plane_estimates.cpp), each the 2D form of a 1D equation.
// A gradient is two operators: u_,x and u_,y.
struct Gradient {
  Sparse x, y;
};
Sparse sph_value(const Cloud& C);     // Eq. 3:  u^h_I = Σ_J u_J w_IJ ΔV_J
Sparse cspm_value(const Cloud& C);    // Eq. 5:  Σ_J u_J w_IJ ΔV_J / Σ_J w_IJ ΔV_J
Gradient sph_grad(const Cloud& C);    // Eq. 6:  ∇u_I ≈ −Σ_J u_J ∇w_IJ ΔV_J
Gradient cspm_grad(const Cloud& C);   // Eq. 10 in 2D: the 2×2 moment matrix, exact for linears
Sparse sph_lap(const Cloud& C);       // Eq. 11: ∇²u_I ≈ Σ_J u_J ∇²w_IJ ΔV_J
Sparse corrected_lap(const Cloud& C); // MSPH in 2D: gradient and Hessian together, exact for quadratics
Sparse least_norm_lap(const Cloud& C);// the least Σ c²/(w ΔV) exact for quadratics (GMLS): grows rarely
Sparse pair_lap(const Cloud& C);      // Brookshaw's symmetric pair form: stable, not consistent off the lattice

// The Laplacians by name (--method): corrected | least_norm | pair | sph.
const std::vector<std::string>& laplacian_names();
Sparse laplacian(const Cloud& C, const std::string& method);

}  // namespace plane
