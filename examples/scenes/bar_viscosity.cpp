// bar_viscosity.cpp — artificial viscosity for the bar (--viscosity α; bar.hpp), Monaghan's idea
// for the linear bar on fixed particles: the kick gains ν (v_,xx) over the pairs that approach
// each other, (v_J − v_I)(x_J − x_I) < 0, ν = α h c / 6 (TrixiParticles' αhc/(2d + 4) in d = 1),
// v_,xx in the pair form of Eq. 12's family, Σ_J 2 (v_J − v_I) |∂w_IJ/∂x| Δx_J / |x_J − x_I|
// (exact for quadratics on a uniform interior). Each pair's term is symmetric with the cells as
// weights, so it only removes energy measured in the cells:
// ν Σ_pairs 2|∂w/∂x| Δx_I Δx_J (v_J − v_I)²/r ≥ 0. Real particles only (no mirrors: no flux
// through an end). With α = 0 none of it runs: the scheme is the one without, bit for bit.
#include "bar.hpp"

namespace bar {

void System::viscous_pairs() {
  const sph::Particles P(x, cfg.h_ratio * spacing(cfg), cfg.kernel);
  const double nu = cfg.viscosity * P.h * c / 6;
  cells = P.dx;
  for (std::size_t I = 0; I < x.size(); ++I)
    for (std::size_t J = I + 1; J < P.neighbours(I).second; ++J)
      viscous.push_back({I, J, nu * 2 * std::abs(P.dw_dx(I, J)) / (x[J] - x[I])});
}

void System::viscous_kick(double a, Vec& v) const {
  thread_local Vec dv;
  dv.assign(v.size(), 0);
  for (const ViscousPair& q : viscous) {
    const double dvel = v[q.J] - v[q.I];
    if (dvel >= 0) continue;  // x_J > x_I: approaching when v_J < v_I
    dv[q.I] += q.k * cells[q.J] * dvel;
    dv[q.J] -= q.k * cells[q.I] * dvel;
  }
  for (std::size_t I = 0; I < v.size(); ++I) v[I] += a * dv[I];
}

}  // namespace bar
