// bar_fast.cpp — the bar's two operators in fast form (examples/support/fast.hpp), which
// bar::System keeps instead of the sph::Operators from Config::fast_from particles on (bar.hpp says
// why). The only file of the scene that sees the speed layer.
#include "bar.hpp"
#include "examples/support/fast.hpp"

namespace bar {

std::shared_ptr<const fast::Operator> fast_form(const sph::Operator& D) {
  return std::make_shared<const fast::Operator>(D);
}

double fast_apply(const fast::Operator& F, const Vec& u, Vec& out, double a, double g, bool track) {
  if (track) return F.apply_add_max(u, out, a, g, 0);
  F.apply_add(u, out, a, g, 0);
  return 0;
}

}  // namespace bar
