// plane_cli.hpp — what the programs on the square share (plate_derivatives, plate_heat): the
// flags of the particles (--layout, --jitter, --seed, --kernel), the four kinds of particle the
// summaries report on, and an operator's size before it is built (for ex::Work).
#pragma once
#include <cmath>
#include <string>
#include <vector>

#include "examples/operators/plane.hpp"
#include "examples/support/cli.hpp"
#include "sph.hpp"

namespace ex {

struct PlaneFlags {
  std::string kernel = "cubic";
  std::string layout = "lattice";
  double jitter = 0.3;
  long seed = 1;
  void add(Cli& cli) {
    std::vector<std::string> names;
    for (const sph::Kernel* K : sph::kernels()) names.push_back(K->name);
    cli.choice("--kernel", kernel, names, "smoothing kernel: cubic = Eq. 4's spline (support 2h), quintic (3h), wendland_c2 (2h)");
    cli.choice("--layout", layout, {"lattice", "jittered", "graded", "scattered"},
               "the particles: the square lattice, each site moved by up to +-J dx (--jitter), the 1D grading in x and y, "
               "or a Poisson-disk set with no lattice (the edges at spacing dx)");
    cli.real("--jitter", jitter, 0, 0.5, "J of --layout jittered, in mean spacings", false, true);
    cli.integer("--seed", seed, 0, 2147483647, "seed of --layout jittered or scattered (the same seed, the same particles)");
  }
  const sph::Kernel& K() const { return sph::kernel_named(kernel); }
  plane::Layout plane_layout() const {
    plane::Layout L;
    L.kind = plane::kind_named(layout);
    L.jitter = jitter;
    L.seed = unsigned(seed);
    return L;
  }
};

// Where a particle is, for the summaries: at a corner, on an edge, near one (within the
// kernel's support of an edge, where the sums are one-sided) or inside (every sum whole).
enum class Where { corner, edge, near, inside };
inline const char* where_name(Where w) {
  return w == Where::corner ? "corner" : w == Where::edge ? "edge" : w == Where::near ? "near" : "inside";
}
inline Where where(const plane::Plate& P, std::size_t I, double support) {
  if (plane::corner(P.edge[I])) return Where::corner;
  if (P.edge[I]) return Where::edge;
  const double d = std::min({P.x[I], P.y[I], P.L - P.x[I], P.L - P.y[I]});
  return d < support ? Where::near : Where::inside;
}

// The neighbours of a particle with its whole support inside, π(κh/Δx)² + 1 (for estimates of
// the work), and the bytes of a sparse operator of N such rows (8 B a coefficient, 4 a column).
inline double plane_row_width(double h_ratio, const sph::Kernel& K) {
  const double R = K.support * h_ratio;
  return 3.14159265358979323846 * R * R + 1;
}
inline double sparse_bytes(double N, double width) { return N * (width * 12 + 16); }

}  // namespace ex
