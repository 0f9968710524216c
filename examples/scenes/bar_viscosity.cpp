// bar_viscosity.cpp — artificial viscosity for the bar (--viscosity α; bar.hpp), Monaghan's idea
// for the linear bar on fixed particles: the kick gains ν (v_,xx) over the pairs that approach
// each other, (v_J − v_I)(x_J − x_I) < 0, ν = α h c / 6 (TrixiParticles' αhc/(2d + 4) in d = 1),
// v_,xx in the pair form of Eq. 12's family, Σ_J 2 (v_J − v_I) |∂w_IJ/∂x| H_J / |x_J − x_I|, with
// the scheme's own norm H as the volumes: the cells Δx_J for cspm and fd (the form is then exact
// for quadratics on a uniform interior), sbp's and sbp2's H for those (a quadrature as good as
// the cells: sbp2's is exact for cubics). Why H and not the cells: the energy the scheme keeps is
// ½ Σ H_I (ρv² + σ²/E), and with H as the volumes each pair's term is symmetric in it,
//   ρ Σ_I H_I v_I Δv_I = −ρ ν Σ_pairs 2|∂w/∂x| H_I H_J (v_J − v_I)²/r ≤ 0:
// the viscosity only removes that energy, on any layout. With the cells as volumes under sbp's H
// the pairs were not symmetric in H, and jittered runs made energy in single steps (2e-7 to 1e-6
// of the work). Where in the step: leapfrog keeps E = ρ/2 v^{n−½}·H v^{n+½} + σ·Hσ/(2E), which
// depends on v^{n−½} only through the velocity at the level, w = v^{n−½} + (Δt/2) D_σσ/ρ. So the
// kick (System::kick) takes half the force, then the viscous step on w, then the other half:
// E then changes by ρ/2 (w'·Hw' − w·Hw) = ρΔt w·H N w + ρ/2 Δt² |N w|²_H ≤ 0 (N the viscous
// operator, H·N symmetric and ≤ 0) while Δt ρ(−N) ≤ 2, the explicit viscous step's own limit
// (System::viscous_number; above it the viscosity makes energy and can make a stable run grow:
// measured, --method sbp2 --viscosity 30 --n 201 made energy, cspm at α = 20 grew).
// Applied before the whole force instead, E also changed by a cross term Δt² (N w)·H D_σσ of
// either sign, and single steps gained up to 5e-11 of the work (sbp2, jitter 0.47). Real particles
// only (no mirrors: no flux through an end). With α = 0 none of it runs: the scheme is the one
// without, bit for bit.
#include "bar.hpp"

#include <algorithm>

namespace bar {

void System::viscous_pairs() {
  const sph::Particles P(x, cfg.h_ratio * spacing(cfg), cfg.kernel);
  const double nu = cfg.viscosity * P.h * c / 6;
  for (std::size_t I = 0; I < x.size(); ++I)
    for (std::size_t J = I + 1; J < P.neighbours(I).second; ++J)
      viscous.push_back({I, J, nu * 2 * std::abs(P.dw_dx(I, J)) / (x[J] - x[I])});
}

// Δt ρ(−N) bounded by Gershgorin, all pairs active (dropping pairs only lowers it): row I of −N
// has diagonal Σ_J k_IJ H_J and off-diagonals of the same total, so ρ(−N) ≤ max_I 2 Σ_J k_IJ H_J.
// A bound, not the radius (power iteration, tests/test_riemann.cpp): 1.05 times it on the uniform
// layout, up to 1.65 times on jittered ones, where the warning it gives comes early.
double System::viscous_number() const {
  Vec row(x.size(), 0);
  for (const ViscousPair& q : viscous) {
    row[q.I] += 2 * q.k * norm[q.J];
    row[q.J] += 2 * q.k * norm[q.I];
  }
  return dt * (row.empty() ? 0 : *std::max_element(row.begin(), row.end()));
}

void System::viscous_kick(double a, Vec& v) const {
  thread_local Vec dv;
  dv.assign(v.size(), 0);
  for (const ViscousPair& q : viscous) {
    const double dvel = v[q.J] - v[q.I];
    if (dvel >= 0) continue;  // x_J > x_I: approaching when v_J < v_I
    dv[q.I] += q.k * norm[q.J] * dvel;
    dv[q.J] -= q.k * norm[q.I] * dvel;
  }
  for (std::size_t I = 0; I < v.size(); ++I) v[I] += a * dv[I];
}

}  // namespace bar
