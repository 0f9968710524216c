// plate.hpp — heat conduction in the square plate, the 2D counterpart of the rod (rod.hpp, Fig. 5):
//
//   Ṫ = κ ∇²T = κ (T_,xx + T_,yy),  κ = k/(ρc) = 1,  (x, y) ∈ [0, L]², L = 0.1 m,  T(x, y, 0) = 0,
//   (a) Case::all_hot:   T = 1 on all four edges;
//   (b) Case::insulated: T = 1 on x = 0, y = 0 and y = L; ∂T/∂x = 0 on x = L.
//
// The exact solution needs no new series. θ = 1 − T/T_hot obeys the same equation, is 1 at t = 0
// and zero (or of zero normal slope) on the edges; the product θ₁(x, t)·θ₁(y, t) of two rod
// solutions of the same kind does too, for (θ₁θ₁)_t = θ₁,t θ₁ + θ₁ θ₁,t = κ(θ₁,xx θ₁ + θ₁ θ₁,yy) =
// κ ∇²(θ₁θ₁), with the product of the initial values 1·1 = 1 and each edge's condition kept by the
// factor it belongs to. By uniqueness θ = θ₁(x)θ₁(y): the rod of Fig. 5a (θ₁ = 1 − rod::hot_ends
// on [0, L]) in y, and in x the same for (a), Fig. 5b's (the half of a rod of length 2L) for (b).
// tests/test_plate.cpp checks the identity against the 2D eigenfunction series, summed there.
//
// The discretisation: the Laplacian by plane::laplacian (the corrected one by default, MSPH in
// 2D, exact for quadratics), on the particles and their mirrors: T odd about T_hot across a hot
// edge, even across the insulated one (plane::with_mirrors; the corners imaged twice). The rows
// of the particles on hot edges are zero: their T stays T_hot. Everything that belongs to the
// scene lives here (parameters, exact solution, the assembled system, the march); its flags
// and files are examples/figures/plate_heat.cpp's.
#pragma once
#include <cstddef>
#include <functional>
#include <string>
#include <vector>

#include "examples/operators/plane.hpp"
#include "sph.hpp"

namespace plate {

using sph::Vec;

enum class Case {
  all_hot,   // (a): T = T_hot on all four edges
  insulated  // (b): T = T_hot on x = 0, y = 0, y = L; ∂T/∂x = 0 on x = L
};

struct Config {
  // The scene (SI units).
  double kappa = 1;   // diffusivity k/(ρc) [m²/s]
  double L = 0.1;     // side of the plate [m]
  double T_hot = 1;   // the held edges' temperature [K above the initial 0]
  Case edges = Case::all_hot;
  // The discretisation.
  std::size_t n = 41;               // particles a side, both ends included (scattered: about n² in all)
  plane::Layout layout;             // where they sit (the square lattice)
  double h_ratio = 1.5;             // h/Δx, Δx = L/(n − 1)
  sph::Kernel kernel = sph::cubic;  // Eq. 4
  std::string method = "corrected"; // ∇²: corrected (MSPH in 2D) | least_norm (GMLS) | pair (Brookshaw) | sph (Eq. 11)
  double dt_factor = 0.5;           // Δt as a fraction of the largest stable step 2/ρ(κ∇²)
  Vec times = {1e-4, 5e-4, 1e-3, 2e-3, 5e-3};  // output times [s] (L²/(2π²κ) ≈ 0.5 ms)
  sph::Integrator integrator = sph::Integrator::euler;  // euler (the paper's) or heun (2nd order in time)
  double blowup = 10;               // stop when |T| > blowup·T_hot or T is not finite
};

// θ₁ of a rod of length ℓ held at θ = 0 at both ends, θ₁ = 1 at t = 0 (rod::hot_ends' complement).
double theta_rod(double x, double t, double ell, double kappa);
// T(x, y, t) = T_hot (1 − θ₁(x)·θ₁(y)), ℓ = L in y; in x ℓ = L (a), 2L (b).
double T_exact(const Config& cfg, double x, double y, double t);

// The assembled semi-discrete system Ṫ = K T + b T_hot on the plate's particles, built once.
class System {
 public:
  Config cfg;
  plane::Plate P;
  plane::Sparse K;              // κ∇² with the mirrors folded in; zero rows on the held particles
  std::vector<plane::Index> held;  // the particles on hot edges
  std::size_t neighbours = 0;   // of all rows together, with the mirrors (the operator's size before folding)

  explicit System(const Config& cfg);
  void rate(const Vec& T, Vec& T_dot) const { K.apply(T, T_dot, cfg.T_hot); }
  void initial(Vec& T) const;   // T = 0, T_hot on the held particles
  // Ṫ = K T with zero data and zero held values: the linear map whose spectrum decides stability.
  void linear(const Vec& in, Vec& out) const;
};

struct Profile {
  double t;          // output time [s], hit exactly
  Vec T, T_exact;    // at every particle
  double max_error;  // max_I |T_I − T_exact(x_I, y_I, t)|
  std::size_t worst; // the particle where it is
};
struct Result {
  double dt = 0, dt_stable = 0;  // the step used, 2/ρ(κ∇²) [s]
  std::size_t steps = 0;
  std::vector<Profile> profiles;
  bool blew_up = false;
  std::size_t blowup_step = 0;
  double blowup_time = 0;
};
// Marches from T = 0 through cfg.times (sorted, each once), the last step before each shortened to
// land on it; dt = cfg.dt_factor · dt_stable. keep_fields false keeps only the errors (a benchmark).
// on_step(steps), when given, after every step (a progress display).
Result run(const System& S, double dt_stable, bool keep_fields = true,
           const std::function<void(std::size_t)>& on_step = {});

// The largest stable forward-Euler (and heun) step 2/ρ(κ∇²) [s], ρ by power iteration on
// System::linear; and 2/(Gershgorin's bound), never above it, for estimates made in advance.
double dt_stable(const System& S);
double dt_safe(const System& S);
// The largest real part of the spectrum of System::linear, by the dense eigenvalue solver
// (examples/support/dense_eigen.hpp): for N up to a few thousand only. Positive: growth at any Δt.
double max_growth_rate(const System& S);

// The step limit measured, not predicted: the largest Δt (to the relative tolerance tol) for
// which `steps` steps of cfg.integrator on System::linear, from a seeded random state, end no
// larger than they began (bisection in [0.5, 1.5]·guess).
double measured_limit(const System& S, double guess, std::size_t steps = 4000, double tol = 1e-3);

const char* case_name(Case c);  // all-hot | insulated
std::string blowup_cause(const Config& cfg);

}  // namespace plate
