// layout.hpp — where the particles sit on [a, b]: the uniform layout of the paper, the paper's
// graded remedy (finer spacing near both ends) or a seeded jitter (particles off the lattice).
// Every scene and study takes one (--graded, --jitter J --seed S).
#pragma once
#include <cstdio>
#include <stdexcept>
#include <string>

#include "sph.hpp"

namespace methods {

using sph::Vec;

// Where the particles sit (--graded, --jitter J --seed S): uniform unless told otherwise.
// The two are not combined: the library jitters a uniform layout only.
struct Layout {
  bool graded = false;    // the paper's finer spacing near both ends (sph::graded_layout, β = 0.5)
  double jitter = 0;      // each interior particle moved by up to ±jitter·Δx, in [0, 0.5)
  unsigned seed = 1;      // the jitter's seed: the same seed gives the same layout
  bool uniform() const { return !graded && jitter == 0; }
  Vec on(double a, double b, std::size_t n) const {
    if (graded && jitter > 0) throw std::invalid_argument("a layout is graded or jittered, not both");
    return graded ? sph::graded_layout(a, b, n) : jitter > 0 ? sph::jittered_layout(a, b, n, jitter, seed)
                                                            : sph::uniform_layout(a, b, n);
  }
  std::string describe() const {
    if (graded) return "graded";
    char buf[64];
    std::snprintf(buf, sizeof buf, "jitter %g (seed %u)", jitter, seed);
    if (jitter > 0) return buf;
    return "uniform";
  }
};

}  // namespace methods
