// bar_run.hpp — what a march of the bar of Fig. 4 (examples/scenes/bar.hpp) from rest returns (Result)
// and run() itself, declared: its body (the growth checks, the probe against the exact
// solution, the snapshots and the energy ledger) is in bar.cpp, compiled once.
#pragma once
#include <algorithm>
#include <cmath>
#include <cstddef>
#include <functional>
#include <vector>

#include "bar_exact.hpp"
#include "bar_scene.hpp"
#include "sph.hpp"

namespace bar {

struct Snapshot { double t; Vec sigma, v; };  // the bar at the level nearest a requested time [s], [Pa], [m/s]
struct Result {
  Vec x;                         // where the values belong [m]: the particles (riemann: its cells' centres)
  double dt = 0;                 // time step [s]
  std::size_t steps = 0;         // steps taken
  Vec t, sigma, sigma_exact, sigma_modal;  // at the probe, one entry per level n·dt (σ interpolated)
  std::vector<Snapshot> snapshots;
  double l1 = 0, l1_modal = 0;   // Σ|σ − σ_exact| / Σ|σ_exact| over the levels (modal: its own)
  double max_probe = 0;          // largest |σ| at the probe [Pa] (exact: |p0|)
  double max_bar = 0;            // largest |σ| anywhere on the bar [Pa] (exact: 2|p0|, fixed end)
  // The energy ledger (leapfrog and riemann; docs/findings.md, finding 9), per unit area [J/m²]:
  // energy at the start and the end, the work done on the bar through its ends, the energy the
  // scheme removed (work − change), and the least removed in one step (< 0: the step made some).
  bool ledger = false, energy_grew = false;  // energy_grew: stopped by the ledger's guard
  double energy_start = 0, energy_end = 0, work = 0, dissipated = 0, least_step = INFINITY;
  bool blew_up = false;          // the run stopped at the first sign of growth
  std::size_t blowup_step = 0;   // the level at which |σ| > blowup·|p0| or not finite (forward
  double blowup_time = 0;        // Euler: or the energy 1.5 times its value after the pulse) [s]
};

// Marches Eq. 13 from rest to cfg.t_end with a fixed Δt = cfl·Δx/c (`steps` steps: the caller
// has checked floor(t_end/Δt) is representable); stops at the first sign of growth.
// on_level(n), when given, is called at every level (a progress display). In bar.cpp.
Result run(const System& S, std::size_t steps, const std::function<void(std::size_t)>& on_level = {});
// floor(t_end/Δt) steps, for callers that have checked it is representable.
inline std::size_t steps_to(const Config& cfg) { return std::size_t(std::floor(cfg.t_end / time_step(cfg) * (1 + 1e-12))); }
inline Result run(const Config& cfg) { return run(System(cfg), steps_to(cfg)); }

}  // namespace bar
