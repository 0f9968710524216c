// test_plate.cpp — the plate (examples/scenes/plate.hpp): its exact solution, the product of two
// rod solutions, against the 2D eigenfunction series summed here; the march's largest error at
// t = 0.002 s falling at order 2 on the lattice; the predicted step limit against the measured
// one; the spectrum real and negative on the lattice, a growing mode found on a disordered layout
// and the pair Laplacian free of one there.
#include <doctest/doctest.h>

#include <cmath>
#include <vector>

#include "examples/scenes/plate.hpp"
#include "sph.hpp"

namespace {

const double pi = 3.14159265358979323846;

// θ = 1 − T of the plate by separation of variables in 2D, independently of the rods: for (a)
// θ = Σ_{m,k odd} 16/(mkπ²) sin(mπx/L) sin(kπy/L) e^{−κπ²(m² + k²)t/L²} (the double sine
// series of θ(0) = 1); for (b) the x modes are those of a zero value at x = 0 and a zero slope
// at x = L, sin((2j + 1)πx/(2L)), with the coefficient 4/((2j + 1)π). Terms up to 399: the
// neglected ones below e^{−π²·400²·κt/(4L²)}, nothing at t ≥ 1e-4 s.
double theta_series(bool insulated, double x, double y, double t, double L) {
  double sum = 0;
  for (int m = 1; m < 400; m += 2) {
    const double ax = insulated ? m * pi / (2 * L) : m * pi / L;
    const double X = 4 / (m * pi) * std::sin(ax * x) * std::exp(-ax * ax * t);
    if (std::abs(X) < 1e-300) continue;
    for (int k = 1; k < 400; k += 2) {
      const double ay = k * pi / L;
      sum += X * 4 / (k * pi) * std::sin(ay * y) * std::exp(-ay * ay * t);
    }
  }
  return sum;
}

}  // namespace

TEST_CASE("the plate's exact solution: the product of two rods equals the 2D eigenfunction series") {
  for (const plate::Case c : {plate::Case::all_hot, plate::Case::insulated}) {
    plate::Config cfg;
    cfg.edges = c;
    double most = 0;
    for (const double t : {1e-4, 5e-4, 2e-3, 1e-2})
      for (int i = 0; i <= 10; ++i)
        for (int j = 0; j <= 10; ++j) {
          const double x = cfg.L * i / 10, y = cfg.L * j / 10.0;
          const double series = 1 - theta_series(c == plate::Case::insulated, x, y, t, cfg.L);
          most = std::max(most, std::abs(plate::T_exact(cfg, x, y, t) - series));
        }
    INFO("case " << plate::case_name(c) << ": largest difference " << most);
    CHECK(most < 1e-12);
  }
  // And the conditions themselves: T = 1 on a held edge; on x = L of (b) ∂T/∂x = 0 (a central
  // difference across the edge of the even extension is 0 exactly, so a one-sided one: O(δ²)).
  plate::Config b;
  b.edges = plate::Case::insulated;
  const double d = 1e-6, t = 1e-3;
  CHECK(plate::T_exact(b, 0, 0.03, t) == doctest::Approx(1).epsilon(1e-15));
  const double slope = (3 * plate::T_exact(b, b.L, 0.04, t) - 4 * plate::T_exact(b, b.L - d, 0.04, t) +
                        plate::T_exact(b, b.L - 2 * d, 0.04, t)) / (2 * d);
  CHECK(std::abs(slope) < 1e-6);
  CHECK(plate::T_exact(b, b.L / 2, b.L / 2, 0) == 0);
}

TEST_CASE("the plate's largest error at t = 0.002 s falls at order 2 on the lattice, (a) and (b), corrected Laplacian, euler") {
  for (const plate::Case c : {plate::Case::all_hot, plate::Case::insulated}) {
    std::vector<double> e;
    for (const std::size_t n : {21, 41, 81}) {
      plate::Config cfg;
      cfg.edges = c;
      cfg.n = n;
      cfg.times = {0.002};
      const plate::System S(cfg);
      e.push_back(plate::run(S, plate::dt_stable(S), false).profiles.at(0).max_error);
    }
    for (std::size_t k = 1; k < e.size(); ++k) {
      const double order = std::log2(e[k - 1] / e[k]);
      INFO("case " << plate::case_name(c) << ": error " << e[k - 1] << " then " << e[k] << ", order " << order);
      CHECK(order >= 1.8);
      CHECK(order <= 2.2);
    }
  }
}

TEST_CASE("the step limit 2/rho predicted by power iteration is within 1 % of the one measured on the march (lattice)") {
  for (const sph::Integrator m : {sph::Integrator::euler, sph::Integrator::heun})
    for (const plate::Case c : {plate::Case::all_hot, plate::Case::insulated}) {
      plate::Config cfg;
      cfg.n = 17;
      cfg.edges = c;
      cfg.integrator = m;
      const plate::System S(cfg);
      const double predicted = plate::dt_stable(S), measured = plate::measured_limit(S, predicted, 4000, 1e-3);
      INFO("case " << plate::case_name(c) << ", predicted " << predicted << " s, measured " << measured << " s");
      CHECK(std::abs(predicted / measured - 1) < 0.01);
      CHECK(plate::dt_safe(S) <= predicted);  // Gershgorin's step is never above it
    }
}

TEST_CASE("the spectrum: real and negative on the lattice; a growing mode on a disordered layout, none for the pair form") {
  plate::Config cfg;
  cfg.n = 17;
  const plate::System lattice(cfg);
  // The slowest mode of (a), sin(πx/L) sin(πy/L): λ = −2π²κ/L² (−1974 /s), and the discrete one
  // lies near it; every eigenvalue real part below it.
  CHECK(plate::max_growth_rate(lattice) == doctest::Approx(-2 * pi * pi / (cfg.L * cfg.L)).epsilon(0.02));
  // Jitter 0.45 at h = Δx: the corrected Laplacian's 5x5 systems are nearly singular at some
  // particle and the operator has an eigenvalue of positive real part; the run grows (and stops).
  cfg.layout.kind = plane::Kind::jittered;
  cfg.layout.jitter = 0.45;
  cfg.layout.seed = 23;
  cfg.h_ratio = 1;
  cfg.times = {0.002};
  const plate::System jittered(cfg);
  CHECK(plate::max_growth_rate(jittered) > 0);
  const plate::Result R = plate::run(jittered, plate::dt_stable(jittered), false);
  CHECK(R.blew_up);
  cfg.method = "pair";  // symmetric pairs: no growing mode on the same particles
  CHECK(plate::max_growth_rate(plate::System(cfg)) < 0);
}

TEST_CASE("the least-norm Laplacian: exact for quadratics, and no growing mode where the corrected one grows (held-out seeds)") {
  // Seeds 1-30 and 5001-5030 were measured for the record; these (jitter 0.45, h = dx, n = 17)
  // are others: the corrected form grows on some of them, the least-norm form on none, and its
  // slowest rate stays within 2 % of the exact -2 pi^2 kappa / L^2.
  plate::Config cfg;
  cfg.n = 17;
  cfg.layout.kind = plane::Kind::jittered;
  cfg.layout.jitter = 0.45;
  cfg.h_ratio = 1;
  const double exact = -2 * pi * pi / (cfg.L * cfg.L);
  int corrected_grew = 0;
  for (long seed = 9101; seed <= 9120; ++seed) {
    CAPTURE(seed);
    cfg.layout.seed = seed;
    cfg.method = "corrected";
    corrected_grew += plate::max_growth_rate(plate::System(cfg)) > 0;
    cfg.method = "least_norm";
    CHECK(plate::max_growth_rate(plate::System(cfg)) == doctest::Approx(exact).epsilon(0.02));
  }
  CHECK(corrected_grew >= 1);  // the layouts are hard ones: the test could fail
  // exact for quadratics at every particle, the corners included (round-off of its terms)
  const auto q = [](double x, double y) { return 0.3 + 0.5 * x - 0.2 * y + 1.1 * x * x - 0.6 * x * y + 0.9 * y * y; };
  const plane::Plate P = plane::make_plate(1, 17, cfg.layout);
  const plane::Cloud C(P, 1.5 * P.dx, sph::cubic);  // (no mirrors here: a corner needs more than h = dx)
  sph::Vec u(P.size());
  for (std::size_t I = 0; I < P.size(); ++I) u[I] = q(P.x[I], P.y[I]);
  const sph::Vec L = plane::least_norm_lap(C).apply(u);
  double worst = 0;
  for (double l : L) worst = std::max(worst, std::abs(l - (2 * 1.1 + 2 * 0.9)));
  CHECK(worst < 2e-11);  // 3e-12 measured: exactness lost would be O(1)
}

TEST_CASE("plate::blowup_cause names the Laplacian that grew, and offers only the remedies it has not taken") {
  plate::Config cfg;  // below the step limit: the cause is the operator's own eigenvalues
  cfg.dt_factor = 0.5;
  CHECK(plate::blowup_cause(cfg).find("the corrected Laplacian is not symmetrisable") != std::string::npos);
  CHECK(plate::blowup_cause(cfg).find("--method least_norm grows far more rarely") != std::string::npos);
  cfg.method = "least_norm";
  CHECK(plate::blowup_cause(cfg).find("the least_norm Laplacian") != std::string::npos);
  CHECK(plate::blowup_cause(cfg).find("--method least_norm") == std::string::npos);
  cfg.method = "pair";  // symmetric in the volumes: it cannot grow below its limit
  CHECK(plate::blowup_cause(cfg).find("not expected") != std::string::npos);
  cfg.dt_factor = 1.5;
  CHECK(plate::blowup_cause(cfg).find("above the stability limit") != std::string::npos);
}
