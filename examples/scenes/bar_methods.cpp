// bar_methods.cpp — the bar's derivatives by the operators beyond the paper (bar.hpp): three-point
// differences (fd) with one mirror a side, and the summation-by-parts operators sbp and sbp2,
// which close their own ends (no mirrors) and bring their own norm H. The paper's run (cspm)
// does not come here.
#include "bar.hpp"

#include "examples/operators/by_name.hpp"

namespace bar {

sph::Operator derivative_beyond(const Config& cfg, const Vec& x, Field f, Vec* norm) {
  const double h = cfg.h_ratio * spacing(cfg);
  if (own_ends(cfg)) {  // the operator and its norm H, from one construction
    const sph::Particles P(x, h, cfg.kernel);
    methods::SBP S = cfg.method == "sbp2" ? methods::sbp2(P) : methods::sbp(P);
    if (norm) *norm = std::move(S.H);
    return std::move(S.D);
  }
  const sph::Builder D = methods::dx_builder(cfg.method);  // fd (throws for an unknown name)
  if (norm) *norm = sph::Particles(x, h, cfg.kernel).dx;  // the cells (a temporary: the build's peak holds none)
  if (one_operator(cfg)) return D(sph::Particles(x, h, cfg.kernel));
  using sph::Reflect;
  return f == Field::sigma ? methods::with_mirrors(cfg.method, D, x, h, cfg.kernel, Reflect::odd, Reflect::even)
                           : methods::with_mirrors(cfg.method, D, x, h, cfg.kernel, Reflect::even, Reflect::odd);
}

const std::vector<std::string>& method_names() { return methods::dx_names(); }
double sbp2_h_ratio(const sph::Kernel& K) { return methods::sbp2_h_ratio(K); }
ex::BuildCost own_ends_build_cost(const Config& cfg) {
  return methods::sbp_build_cost(cfg.layout, cfg.n, cfg.h_ratio, cfg.kernel, cfg.method == "sbp2" ? 2 : 1);
}

}  // namespace bar
