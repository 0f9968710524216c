// bar_exact.hpp — the exact solutions of the bar of Fig. 4 (examples/scenes/bar.hpp): the method of
// images (d'Alembert) and the modal sum, against which bar_run.hpp measures every run.
#pragma once
#include <cmath>
#include <cstddef>
#include <vector>

#include "bar_scene.hpp"

namespace bar {

// Exact solution by the method of images (d'Alembert): the incident wave p(t − x/c), its
// reflection at the fixed end with the same sign (the stress doubles where they overlap),
// at the free end with the opposite sign (compression returns as tension), and so on:
//   σ(x, t) = Σ_{n≥0} (−1)^n [p(t − (2nL + x)/c) + p(t − (2(n+1)L − x)/c)].
// The pulse lasts t_pulse, so only the images that arrived less than t_pulse ago are nonzero:
// the sum starts at the first of them (a constant number of terms at any t, however late).
inline long first_image(const Config& cfg, double x, double t) {
  const double c = wave_speed(cfg), L = cfg.L;
  return std::max(0L, long(std::floor((c * (t - cfg.t_pulse) - x - 2 * L) / (2 * L))));
}
inline double sigma_images(const Config& cfg, double x, double t) {
  const double c = wave_speed(cfg), L = cfg.L;
  double sum = 0;
  for (long n = first_image(cfg, x, t); (2 * n * L + x) / c <= t; ++n)  // later images have not arrived yet
    sum += (n % 2 ? -1 : 1) * (p(cfg, t - (2 * n * L + x) / c) + p(cfg, t - (2 * (n + 1) * L - x) / c));
  return sum;
}

// A right-going wave carries v = −σ/(ρc), a left-going one v = +σ/(ρc):
//   v(x, t) = (1/ρc) Σ_{n≥0} (−1)^n [−p(t − (2nL + x)/c) + p(t − (2(n+1)L − x)/c)].
inline double v_images(const Config& cfg, double x, double t) {
  const double c = wave_speed(cfg), L = cfg.L;
  double sum = 0;
  for (long n = first_image(cfg, x, t); (2 * n * L + x) / c <= t; ++n)
    sum += (n % 2 ? -1 : 1) * (-p(cfg, t - (2 * n * L + x) / c) + p(cfg, t - (2 * (n + 1) * L - x) / c));
  return sum / (cfg.rho * c);
}

// Modal superposition (the paper's SAP2000 check, undamped), in closed form. Fixed–free modes
// φ_n = cos(k_n x), k_n = (2n − 1)π/(2L); Eq. 13 tested with φ_n gives q̈_n + ω_n² q_n = −2p(t)/(ρL),
// ω_n = c k_n, and Duhamel's integral gives, with t1 = min(t, t_pulse),
//   σ(x, t) = Σ_n (2/(L k_n)) sin(k_n x) ∫_0^t1 p(τ) ω_n sin ω_n(t − τ) dτ;
// for the square pulse the integral is p0 [cos ω_n(t − t1) − cos ω_n t], for the smooth one
// (p = p0 (1 − cos ντ)/2, ν = 2π/t_pulse) that minus (p0 ω_n/4) Σ_± ∫_0^t1 sin(ω_n t − (ω_n ± ν)τ) dτ.
// It tends to the images as the modes grow, slowly (terms ~ 1/n: every mode vanishes at x = 0,
// where σ = p(t)); the square pulse also rings near its fronts, the smooth one does not.
struct Modal {
  Vec a, omega;  // a_n = (2 p0/(L k_n)) sin(k_n x), ω_n = c k_n
  double t_pulse;
  Pulse pulse;
  Modal(const Config& cfg, double x, int modes) : t_pulse(cfg.t_pulse), pulse(cfg.pulse) {
    for (int n = 1; n <= modes; ++n) {
      const double k = (2 * n - 1) * pi / (2 * cfg.L);
      a.push_back(2 * cfg.p0 / (cfg.L * k) * std::sin(k * x));
      omega.push_back(wave_speed(cfg) * k);
    }
  }
  // ∫_0^t1 sin(A − bτ) dτ, with its series where b·t1 is too small to divide by
  static double sin_integral(double A, double b, double t1) {
    if (std::abs(b * t1) < 1e-4) return std::sin(A) * t1 - std::cos(A) * b * t1 * t1 / 2;
    return (std::cos(A - b * t1) - std::cos(A)) / b;
  }
  double operator()(double t) const {
    if (t <= 0) return 0;
    const double t1 = std::min(t, t_pulse), nu = 2 * pi / t_pulse;
    double sigma = 0;
    for (std::size_t n = 0; n < a.size(); ++n) {
      const double w = omega[n];
      double I = std::cos(w * (t - t1)) - std::cos(w * t);  // ∫ ω sin ω(t − τ) dτ over [0, t1]
      if (pulse == Pulse::smooth)
        I = I / 2 - w / 4 * (sin_integral(w * t, w - nu, t1) + sin_integral(w * t, w + nu, t1));
      sigma += a[n] * I;
    }
    return sigma;
  }
};


}  // namespace bar
