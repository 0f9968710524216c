// bar_stability.cpp — the bar's stable time step (bar.hpp, docs/stability.md): the linear
// right-hand side, its spectral radius by power iteration, and why a run that grew did. The
// paper's run takes none of it (its c·Δt/Δx = 0.3 lies below the Gershgorin bound's safe_cfl):
// fig4_stress_wave calls it for a --cfl above that bound, and after a run that grew.
#include <algorithm>
#include <cstdio>

#include "bar.hpp"
#include "examples/operators/spectral.hpp"

namespace bar {

std::function<void(const Vec&, Vec&)> linear_rhs(const System& S) {
  return [&S](const Vec& in, Vec& out) {
    const std::size_t N = S.x.size();
    thread_local Vec v, sigma;
    v.assign(in.begin(), in.begin() + long(N));
    sigma.assign(in.begin() + long(N), in.end());
    // prescribed values carry no unknown
    v.back() = 0;
    sigma[0] = 0;
    out.assign(2 * N, 0);
    thread_local Vec d;
    d.assign(N, 0);
    S.apply_v(sigma, d, 1);
    std::copy(d.begin(), d.end() - 1, out.begin());
    d.assign(N, 0);
    S.apply_sigma(v, d, 1);
    std::copy(d.begin() + 1, d.end(), out.begin() + long(N) + 1);
  };
}

double stable_cfl(const System& S) {
  if (S.cfg.integrator == sph::Integrator::euler) return 0;
  return 2 * S.c / (methods::spectral_radius(linear_rhs(S), 2 * S.cfg.n) * spacing(S.cfg));
}

std::string blowup_cause(const Config& cfg) {
  char buf[200];
  if (is_riemann(cfg)) {  // its own one-pass step: a cell passes on at most what it holds
    const double smallest = riemann_smallest_cell(System(cfg));
    std::snprintf(buf, sizeof buf, "c*dt = %.3g of the smallest cell (%.3g dx): above 1 the upwind step passes on more "
                  "than a cell holds; use --cfl %.3g or less", cfg.cfl / smallest, smallest, three_digits_below(smallest));
    if (cfg.cfl > smallest * (1 + 1e-12)) return buf;
    return "growth of the upwind step with c*dt within its smallest cell: not expected";
  }
  if (cfg.integrator == sph::Integrator::euler)
    return "forward Euler is unstable on an undamped wave for any dt; use --integrator symplectic or leapfrog";
  const double limit = stable_cfl(cfg);
  std::snprintf(buf, sizeof buf, "dt above the stability limit c*dt/dx <= %.4g (dt*omega_max <= 2) at h/dx = %g; lower --cfl",
                limit, cfg.h_ratio);
  if (cfg.cfl > limit) return buf;
  if (cfg.viscosity > 0) {
    const System S(cfg);
    if (const double number = S.viscous_number(); number > 2) {
      std::snprintf(buf, sizeof buf, "the explicit viscous step above its limit, dt*rho(N) = %.3g > 2 (--viscosity %g): "
                    "lower --viscosity to %.3g or less, or --cfl", number, cfg.viscosity, three_digits_below(cfg.viscosity * 2 / number));
      return buf;
    }
  }
  if (cfg.boundary == Boundary::paper)
    return "the paper's one-sided end rows give eigenvalues with positive real part for h/dx > 1, a growth no dt "
           "removes; use --boundary ghost (or --h-ratio 1)";
  if (!cfg.layout.uniform() && !own_ends(cfg))
    return "on an irregular layout (" + cfg.layout.describe() + ") method " + cfg.method +
           " loses summation by parts: the operator has eigenvalues with positive real part, a growth no dt "
           "removes; use --method sbp";
  if (cfg.cfl > 0.99 * limit)
    return "dt at the stability limit, which power iteration over-estimates slightly; lower --cfl";
  return "growth with a stable integrator, a dt below the limit and ghost boundaries: not expected";
}

}  // namespace bar
