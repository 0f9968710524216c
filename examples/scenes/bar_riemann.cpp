// bar_riemann.cpp — the bar with --method riemann (bar.hpp): an exact acoustic Riemann flux
// between neighbouring particles on a limited reconstruction, marched by its own one-pass
// MUSCL–Hancock steps (examples/operators/riemann.hpp explains the scheme). The paper's run
// does not come here.
#include "bar.hpp"

#include "examples/operators/riemann.hpp"

namespace bar {

void System::build_riemann() {  // no operator: faces between neighbours
  const Config& C = cfg;
  upwind = std::make_shared<riemann::Acoustic>(x, cfg.rho, cfg.E, riemann::limiter_named(cfg.limiter),
                                               [&C](double t) { return p(C, t); });
  upwind->primitive = cfg.primitive;
  norm = upwind->H;
  sigma_max = NAN;  // the first level scans σ itself, each step then tallies it (riemann.hpp)
}

Vec riemann_centres(const System& S) { return S.upwind->centre; }

double riemann_smallest_cell(const System& S) {
  return *std::min_element(S.upwind->H.begin() + 1, S.upwind->H.end() - 1) / spacing(S.cfg);
}

void march_riemann(const System& S, std::size_t steps, const std::vector<std::size_t>& snapshot_levels,
                   std::size_t i, Vec& v, Vec& sigma, const Level& level, const Took& took) {
  // Up to four steps a sweep (riemann.hpp, steps: the same bits, the state read once) wherever
  // the levels between them read only σ at the probe's two particles, which the sweep watches,
  // and the tallies: no viscous kick between the steps, no snapshot at those levels, not the last.
  using riemann::Acoustic;
  Acoustic::Watch between{2, {i, i + 1}};
  bool going = true;
  for (std::size_t n = 0; going && level(n, double(n) * S.dt, v, sigma, nullptr) && n < steps; ++n) {
    std::size_t K = 1;
    while (S.viscous.empty() && K < Acoustic::most_steps && n + K < steps &&
           std::find(snapshot_levels.begin(), snapshot_levels.end(), n + K) == snapshot_levels.end())
      ++K;
    double start[Acoustic::most_steps], work[Acoustic::most_steps] = {};
    for (std::size_t k = 0; k < K; ++k) start[k] = double(n + k) * S.dt;
    Acoustic::Tally T[Acoustic::most_steps];
    S.upwind->steps(start, S.dt, K, v, sigma, work, T, between);
    if (!S.viscous.empty()) S.viscous_kick(S.dt, v);  // (K = 1)
    for (std::size_t k = 0; going && k + 1 < K; ++k) {
      took(T[k].sigma_max, T[k].energy_change, work[k]);
      ++n;
      going = level(n, double(n) * S.dt, v, sigma, between.sigma[k]);
    }
    took(T[K - 1].sigma_max, T[K - 1].energy_change, work[K - 1]);
  }
}

}  // namespace bar
