// at_particles.hpp — what Figs. 2 and 3 (and the convergence study) share: the paper's virtual
// points, and the CSV of estimates at the particles with a table of their errors at the ends and
// inside.
#pragma once
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include "examples/support/cli.hpp"
#include "examples/support/output.hpp"
#include "sph.hpp"

namespace ex {

// The paper's virtual points (Figs. 2–3, convergence): K more particles beyond each end,
// continuing the end spacing, where u is known (only then is this possible); the operator op
// is built on the extended layout and read back at the original particles x.
template <class U, class Op>
std::vector<double> at_virtual(const std::vector<double>& x, double h, const sph::Kernel& kernel, std::size_t K, U u,
                               Op op) {
  const sph::Particles P(sph::with_virtual(x, K), h, kernel);
  std::vector<double> uv;
  for (double xj : P.x) uv.push_back(u(xj));
  const std::vector<double> all = op(P).apply(uv);
  return std::vector<double>(all.begin() + long(K), all.begin() + long(K + x.size()));
}

// Figs. 2–3: one CSV row per particle, `x,exact,<one column per estimate>`, then a table of
// each estimate's largest |error| at the two end particles and in the interior (all others),
// also relative to max |exact|, printed to out.report(). Returns the CSV's path.
struct Estimate {
  std::string column, name;   // CSV column, name in the table
  const std::vector<double>* values;
};

inline std::string write_at_particles(Output& out, const std::vector<double>& x,
                               const std::vector<double>& exact,
                               const std::vector<Estimate>& estimates) {
  std::string header = "x,exact";
  for (const auto& e : estimates) header += "," + e.column;
  out.line(header);
  struct Err { double ends = 0, interior = 0; };
  std::vector<Err> err(estimates.size());
  double scale = 0;
  const std::size_t N = x.size();
  for (std::size_t I = 0; I < N; ++I) {
    scale = std::max(scale, std::abs(exact[I]));
    std::vector<double> row = {x[I], exact[I]};
    for (std::size_t m = 0; m < estimates.size(); ++m) {
      const double v = (*estimates[m].values)[I];
      row.push_back(v);
      double& e = (I == 0 || I == N - 1) ? err[m].ends : err[m].interior;
      const double d = std::abs(v - exact[I]);
      e = std::isnan(d) || std::isnan(e) ? NAN : std::max(e, d);  // a nan column stays nan
    }
    out.row(row);
  }
  const std::string path = out.commit();
  std::FILE* r = out.report();
  std::fprintf(r, "(ends: the particles at x = %.6g and x = %.6g; relative: divided by max|exact| = %.6g%s)\n",
               x.front(), x.back(), scale, scale > 0 ? "" : ", so none");
  std::fprintf(r, "%-20s %12s %12s %12s %12s\n", "method", "ends", "ends rel", "interior", "interior rel");
  const auto rel = [scale](double e) { return scale > 0 ? fmt(e / scale, 4) : std::string("-"); };
  for (std::size_t m = 0; m < estimates.size(); ++m)
    std::fprintf(r, "%-20s %12.4g %12s %12.4g %12s\n", estimates[m].name.c_str(), err[m].ends, rel(err[m].ends).c_str(),
                 err[m].interior, rel(err[m].interior).c_str());
  return path;
}

}  // namespace ex
