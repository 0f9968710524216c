// layout_list.hpp — the --layouts flag of the studies that sweep several layouts (tradeoff,
// fronts): a comma-separated list of uniform, graded and jitterJ.
#pragma once
#include <algorithm>
#include <string>
#include <vector>

#include "examples/operators/layout.hpp"
#include "examples/support/cli.hpp"

namespace ex {

// A layout of --layouts by its name: uniform, graded, or jitterJ with 0 < J < 0.5.
struct NamedLayout {
  std::string name;
  methods::Layout layout;
};
inline std::vector<NamedLayout> layouts(const Cli& cli, const std::string& list, unsigned seed) {
  std::vector<NamedLayout> out;
  std::vector<std::string> names;
  if (!Cli::list_items(list, names))
    cli.error("--layouts expects a comma-separated list without empty items, got '" + list + "'");
  for (const std::string& s : names) {
    NamedLayout L{s, {}};
    L.layout.seed = seed;
    double J = 0;
    if (s == "graded") L.layout.graded = true;
    else if (s.rfind("jitter", 0) == 0) {
      if (!Cli::to_real(s.substr(6), J) || !(J > 0 && J < 0.5))  // the one number rule: no hex, no spaces
        cli.error("--layouts: '" + s + "' is not a layout: jitterJ needs 0 < J < 0.5 (e.g. jitter0.2)");
      L.layout.jitter = J;
    } else if (s != "uniform") {
      cli.error("--layouts expects a comma-separated list of uniform, graded, jitterJ (0 < J < 0.5), got '" + s + "'");
    }
    const auto same = [&](const NamedLayout& o) { return o.layout.graded == L.layout.graded && o.layout.jitter == J; };
    if (std::none_of(out.begin(), out.end(), same)) out.push_back(L);  // jitter0.2, jitter0.20: one layout, run once
  }
  if (out.empty()) cli.error("--layouts needs at least one layout");
  return out;
}

}  // namespace ex
