// rod_methods.cpp — the rod's T_,xx by the operators beyond the paper (rod.hpp): three-point
// differences (fd) and the summation-by-parts first derivative applied twice (sbp, sbp2), which
// close their own ends. The paper's run (cspm) does not come here.
#include "rod.hpp"

#include "examples/operators/by_name.hpp"

namespace rod {

sph::Operator second_derivative_beyond(const Config& cfg, const Vec& x) {
  const bool insulated = cfg.ends == Case::insulated;
  const double h = cfg.h_ratio * spacing(cfg);
  if (methods::own_ends(cfg.method))
    return methods::sbp_dxx(sph::Particles(x, h, cfg.kernel), insulated, cfg.method == "sbp2" ? 2 : 1);
  const sph::Builder D2 = methods::dxx_builder(cfg.method, cfg.weight);  // throws for an unknown name
  // Three-point differences have no one-sided slope closure, so their insulated end is the
  // mirror with either boundary.
  return methods::with_mirrors(cfg.method, D2, x, h, cfg.kernel, sph::Reflect::odd,
                               insulated ? sph::Reflect::even : sph::Reflect::odd);
}

const std::vector<std::string>& method_names() { return methods::dxx_names(); }
double sbp2_h_ratio(const sph::Kernel& K) { return methods::sbp2_h_ratio(K); }

ex::BuildCost build_cost(const Config& cfg) {
  const double N = double(cfg.n), W = double(ex::band_width(cfg.layout, cfg.n, cfg.h_ratio, cfg.kernel));
  ex::BuildCost c{N * (24 + 8 * W + 8), N * (0.3e-6 + 0.05e-6 * W)};
  if (own_ends(cfg)) {
    const ex::BuildCost b = methods::sbp_build_cost(cfg.layout, cfg.n, cfg.h_ratio, cfg.kernel, cfg.method == "sbp2" ? 2 : 1);
    c = {b.bytes + N * (100 + 16 * W + 8), b.seconds + N * W * W * 5e-9, b.threads};
  }
  return c;
}

}  // namespace rod
