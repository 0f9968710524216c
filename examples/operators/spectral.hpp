// spectral.hpp — how large an operator's eigenvalues are, for the time-step limits of the scenes
// and the studies (docs/stability.md). In spectral.cpp, compiled once.
#pragma once
#include <cstddef>
#include <functional>

#include "sph.hpp"

namespace methods {

using sph::Vec;

// Stability (the scenes' and the studies' tool, beyond the paper): explicit updates are stable while Δt times the spectral radius ρ stays inside
// the integrator's region. Two estimates of ρ for an operator's spectrum:
// a rigorous upper bound (Gershgorin: every eigenvalue lies in a disc of radius Σ_J |c_IJ|),
double gershgorin_bound(const sph::Operator& D);
// and ρ itself by power iteration (a linear map A on n unknowns), with the growth over two
// iterations so that a complex pair of dominant eigenvalues does not stall it. It approaches
// ρ from below, slowly when the largest eigenvalues cluster: a Δt limit computed from it is a
// slight over-estimate (docs/stability.md measures how much); keep a margin below it.
double spectral_radius(const std::function<void(const Vec& in, Vec& out)>& A, std::size_t n,
                       int iterations = 500);

}  // namespace methods
