// bar.hpp — the stress wave in an elastic bar, Sec. 5.1 and Fig. 4 of the paper.
//
//   Eq. 13  v̇ = σ_,x / ρ,   σ̇ = E v_,x        (v and σ both carried on the particles)
//   Eq. 14  c = √(E/ρ); E = 227 GPa, ρ = 7800 kg/m³, L = 0.1 m; at rest at t = 0;
//           σ(0, t) = p(t) = −1 GPa for 0 ≤ t < 5.561 µs (compression is negative), Δt = 0.3 Δx/c
//           (beyond the paper, --pulse smooth: p(t) = p0 sin²(πt/T) on the same 0 ≤ t < T, a pulse
//           whose exact solution is smooth enough to show each method's order; the square one
//           is a step, and every method converges in L1 at order ½ or below on it)
//   Eq. 15  fixed at x = L: v(L, t) = 0; free at x = 0 once the pulse is over: σ(0, t) = 0.
//
// The scene only: its parameters (Config), exact solutions (images, modal sum), the assembled
// system (System) and run(); its stability is examples/scenes/spectrum.hpp. Nothing here writes a file.
// Boundaries: paper — the end particle carries the prescribed value (σ_1 = p(t), v_N = 0), the
// rows near the ends are one-sided; ghost — mirror particles (sph::assemble): σ odd about p(t)
// and v even at x = 0, v odd about 0 and σ even at x = L (the wave equation's reflection
// principle: σ_,xx = p̈/c² = 0 at x = 0, σ_,x = ρ v̇ = 0 at x = L). Why ghost is the default
// (docs/stability.md): the paper's one-sided rows give eigenvalues with positive real part for
// every h/Δx > 1, a growth no Δt removes; with mirrors on a uniform layout the rows obey
// summation by parts, H_v D_σ = −(H_σ D_v)ᵀ (H the cells): the energy ½ Σ H (ρv² + σ²/E) is kept.
//
// In three parts, in the order of the scene: bar_scene.hpp (Config, p(t), the operators, System),
// bar_exact.hpp (the method of images, the modal sum) and bar_run.hpp (Result, run). The bodies of
// System and run (the march, its checks and the energy ledger) are in bar.cpp, compiled once.
#pragma once
#include "bar_exact.hpp"
#include "bar_run.hpp"
#include "bar_scene.hpp"
