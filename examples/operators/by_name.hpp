// by_name.hpp — the derivative operators a scene offers by name (--method): the core's Eq. 10
// and Eq. 12 (cspm), three-point differences (fd.hpp) and the summation-by-parts operators
// (sbp.hpp), each assembled with the scene's mirror particles or, for sbp and sbp2, closing their
// own ends.
#pragma once
#include <string>
#include <vector>

#include "fd.hpp"
#include "sbp.hpp"
#include "sph.hpp"

namespace methods {

using sph::Vec;

// A builder with mirror particles at both ends (sph::assemble: as many as the kernel's support
// reaches), except fd, which reads its nearest neighbours only: one mirror a side whatever h is
// (the same rows: the other mirrors carry no coefficient), so no h is refused for fd.
inline sph::Operator with_mirrors(const std::string& method, const sph::Builder& D, const Vec& x, double h,
                                  const sph::Kernel& K, sph::Reflect left, sph::Reflect right) {
  if (method != "fd") return sph::assemble(D, x, h, K, left, right);
  return sph::fold_ghosts(D(sph::Particles(sph::mirrored(x, 1, 1), h, K)), 1, 1, left, right);
}

// The first-derivative methods a scene offers by name (--method).
inline const std::vector<std::string>& dx_names() {
  static const std::vector<std::string> names = {"cspm", "fd", "sbp", "sbp2"};
  return names;
}
// The methods that close their own ends (summation by parts on the real particles, the end
// values imposed strongly): a scene builds them without mirrors and ignores --boundary.
inline bool own_ends(const std::string& name) { return name == "sbp" || name == "sbp2"; }
inline sph::Builder dx_builder(const std::string& name) {
  if (name == "cspm") return sph::cspm_dx;  // Eq. 10
  if (name == "fd") return fd_dx;
  if (name == "sbp") return sbp_dx;  // summation by parts on any layout, no mirrors (see sbp)
  if (name == "sbp2") return sbp2_dx;  // the same, exact for quadratics (see sbp2)
  throw std::invalid_argument("unknown derivative method '" + name + "'");
}

// The second-derivative methods a scene offers by name (the rod's --method): Eq. 12 (cspm, with
// its weight S), three-point differences (fd), and the summation-by-parts first derivative
// applied twice (sbp, sbp2), which close their own ends and so are built by sbp_dxx from the
// end conditions, not from a builder and mirrors.
inline const std::vector<std::string>& dxx_names() {
  static const std::vector<std::string> names = {"cspm", "fd", "sbp", "sbp2"};
  return names;
}
inline sph::Builder dxx_builder(const std::string& name, sph::Weight S = sph::Weight::absgrad) {
  if (name == "cspm") return [S](const sph::Particles& P) { return sph::cspm_dxx(P, S); };  // Eq. 12
  if (name == "fd") return fd_dxx;
  if (own_ends(name)) throw std::invalid_argument("'" + name + "' closes its own ends: build it with methods::sbp_dxx");
  throw std::invalid_argument("unknown second-derivative method '" + name + "'");
}

}  // namespace methods
