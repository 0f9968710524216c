// bar.cpp — the bar of Fig. 4 (bar.hpp): the derivatives, the assembled system, run() and what
// a run costs, compiled once and linked into every program and the tests.
#include "bar.hpp"

#include <cstdio>

#include "examples/operators/spectral.hpp"
#include "examples/support/band_width.hpp"

namespace bar {

// --- The derivatives and the system ---------------------------------------------------------

sph::Operator derivative(const Config& cfg, const Vec& x, Field f, Vec* norm) {
  if (cfg.method != "cspm") return derivative_beyond(cfg, x, f, norm);  // bar_methods.cpp
  const double h = cfg.h_ratio * spacing(cfg);
  if (norm) *norm = sph::Particles(x, h, cfg.kernel).dx;  // the cells (a temporary: the build's peak holds none)
  if (cfg.boundary == Boundary::paper) return sph::cspm_dx(sph::Particles(x, h, cfg.kernel));  // Eq. 10, one-sided near the ends
  using sph::Reflect;  // Eq. 10 on the particles and their mirrors, folded back
  return f == Field::sigma ? sph::assemble(sph::cspm_dx, x, h, cfg.kernel, Reflect::odd, Reflect::even)
                           : sph::assemble(sph::cspm_dx, x, h, cfg.kernel, Reflect::even, Reflect::odd);
}

System::System(const Config& cfg_)
    : cfg(cfg_), c(wave_speed(cfg_)), dt(time_step(cfg_)), x(cfg_.layout.on(0, cfg_.L, cfg_.n)) {
  if (cfg.viscosity > 0) viscous_pairs();
  if (is_riemann(cfg)) {  // no operator: faces between neighbours
    build_riemann();
    return;
  }
  // One operator at a time (at 10⁶ particles a full operator is 48 MB, so the peak holds one
  // of them, not two), each kept as it is or, from cfg.fast_from particles on, in its fast form.
  const auto keep = [this](const sph::Operator& D, sph::Operator& plain, std::shared_ptr<const fast::Operator>& fast) {
    if (cfg.n >= cfg.fast_from) fast = fast_form(D);
    else plain = D;
  };
  sph::Operator D = derivative(cfg, x, Field::sigma, &norm);
  const double g_v = methods::gershgorin_bound(D.scale(1 / cfg.rho));
  keep(D, A_v, fast_v);
  // (the rows that can read σ_1 lie within a window's width of it; an end row's window may
  // start past it, as when its coefficient of σ_1 vanishes)
  for (std::size_t I = 0; I < std::min(D.rows(), 2 * D.width + D.bL.size()); ++I)
    p_weight.push_back((D.first[I] == 0 ? D.c[I * D.width] : 0) + (I < D.bL.size() ? D.bL[I] : 0));
  if (!one_operator(cfg)) {  // the first freed before
    D = sph::Operator();
    D = derivative(cfg, x, Field::v);
  }
  D.scale(one_operator(cfg) ? cfg.rho * cfg.E : cfg.E);                          // D_v·E
  const double g_sigma = methods::gershgorin_bound(D);
  keep(D, A_sigma, fast_sigma);
  omega_bound = std::sqrt(g_v * g_sigma);  // ρ(M)² = ρ(M²) ≤ ‖A_v A_σ‖∞ for M = [[0, A_v], [A_σ, 0]]
}

// max_I |u_I|, nan when one is not finite
static double max_abs(const Vec& u) {
  double m = 0;
  for (double x : u) {
    if (x != x) return NAN;
    m = std::max(m, std::abs(x));
  }
  return m;
}

void System::apply_v(const Vec& sigma, Vec& out, double a, double g) const {
  if (fast_v) fast_apply(*fast_v, sigma, out, a, g, false);
  else A_v.apply_add(sigma, out, a, g, 0);
}
double System::apply_sigma(const Vec& v, Vec& sigma, double a) const {
  if (fast_sigma) return fast_apply(*fast_sigma, v, sigma, a, 0, true);  // max |σ| as it writes σ
  A_sigma.apply_add(v, sigma, a);
  return max_abs(sigma);
}

void System::kick(double t, const Vec& sigma, double a, Vec& v) const {  // v += a·(D_σ σ)/ρ
  // With viscosity, a whole kick is half the force, the viscous step, the other half
  // (bar_viscosity.cpp says why); leapfrog's opening and closing half kicks (a = Δt/2) take the
  // force alone: the opening's velocity at the level is the bar at rest, which a viscous step
  // leaves as it is, and the closing's would begin a step that is not taken.
  if (viscous.empty() || a < 0.75 * dt) return apply_v(sigma, v, a, p(cfg, t));
  thread_local Vec force;
  force.assign(v.size(), 0);
  apply_v(sigma, force, 1, p(cfg, t));
  for (std::size_t I = 0; I < v.size(); ++I) v[I] += a / 2 * force[I];
  v.back() = 0;  // the fixed end, as the viscous step must see it
  viscous_kick(a, v);
  for (std::size_t I = 0; I < v.size(); ++I) v[I] += a / 2 * force[I];
}

sph::TwoFields System::fields() const {
  sph::TwoFields S;
  S.kick = [this](double t, const Vec& sigma, double a, Vec& v) { kick(t, sigma, a, v); };
  S.drift = [this](double, const Vec& v, double a, Vec& sigma) {  // σ += a·E·(D_v v)
    sigma_max = apply_sigma(v, sigma, a);
  };
  S.fix_p = [](double, Vec& v) { v.back() = 0; };                     // fixed at x = L
  S.fix_q = [this](double t, Vec& sigma) { sigma[0] = p(cfg, t); };  // σ(0, t) = p(t)
  return S;
}

// --- run: the march and what it records at each level ---------------------------------------

namespace {

// The energy ledger. Leapfrog (staggered: at level n ≥ 1 v is v^{n−½}) changes the modified
// energy E^n = ρ/2 Σ H v^{n−½} v^{n+½} + Σ H (σ^n)²/(2E) by exactly the work of the datum,
//   E^{n+1} − E^n = Δt ρ/2 (p^n + p^{n+1}) Σ_I H_I w_I v_I^{n+½} + H_1 ((p^{n+1})² − (p^n)²)/(2E),
// w_I how p enters row I of the kick (its coefficient of σ_1 = p, plus the mirrors' datum
// weight), for any scheme whose rows are skew in H away from the data, ρ H A_v = −(H A_σ)ᵀ/E
// on the columns σ_2 … σ_N and the rows v_1 … v_{N−1} (summation by parts: sbp, sbp2 on any
// layout, the mirrors on a uniform one; σ_1's own row, replaced by p, cancels out of the sum).
// What the ledger calls dissipated is that work minus the change: zero to round-off for those
// schemes, > 0 for viscosity. For a scheme not skew in H (the paper's ends, cspm or fd off the
// lattice) the number is only the energy's departure from the work, of either sign: H is not
// what such a scheme keeps. A growth shows anyway, as an energy far beyond the work: every
// 32nd level (every level with viscosity or riemann) the run stops once the energy exceeds
// twice the energy at the start plus the work done so far (the guard of the square pulse
// with the paper's ends, which peaks at 8 GPa by 78 µs, below the 10 GPa amplitude test).
// riemann: E = ½ Σ H (ρv² + σ²/E), its change over each step as the step summed it from the
// faces (riemann.hpp; directly at the first and the last level, and after a viscous kick), and
// the work its own quadrature of p's power.
struct Ledger {
  const System& S;
  const Config& cfg;
  const std::size_t N, steps;
  const double* H;
  bool leapfrog, riemann, per_step;  // per_step: the least step's too
  double energy_prev = 0, step_work = 0, rk_change = 0;  // riemann: the change of the step just taken
  Vec w;                                                  // leapfrog: v^{n+½} from v^{n−½}

  Ledger(const System& S_, std::size_t steps_, bool staggered)
      : S(S_), cfg(S_.cfg), N(S_.cfg.n), steps(steps_), H(S_.norm.data()), leapfrog(staggered),
        riemann(is_riemann(S_.cfg)), per_step(riemann || (leapfrog && !S_.viscous.empty())) {}
  bool on() const { return leapfrog || riemann; }

  double energy_leapfrog(const Vec& v_half, const Vec& sig, double t) {  // E^n
    w = v_half;  // v^{n+½} as the kick without viscosity makes it: the energy leapfrog keeps
    S.apply_v(sig, w, S.dt, p(cfg, t));
    w.back() = 0;
    double e = 0;
    for (std::size_t I = 0; I < N; ++I) e += H[I] * (0.5 * cfg.rho * v_half[I] * w[I] + sig[I] * sig[I] / (2 * cfg.E));
    return e;
  }
  double energy_plain(const Vec& v_, const Vec& sig) const {
    double e = 0;
    for (std::size_t I = 0; I < N; ++I) e += H[I] * (0.5 * cfg.rho * v_[I] * v_[I] + sig[I] * sig[I] / (2 * cfg.E));
    return e;
  }
  double energy_at_rest(const Vec& sig, double t) {  // E⁰: v^{±½} = ±(Δt/2) g, g = A_v σ⁰ + bL p⁰ (v⁰ = 0)
    Vec& g = w;  // (w's memory, needed later anyway: a fresh array is a first touch at 10⁶)
    g.assign(N, 0);
    S.apply_v(sig, g, 1, p(cfg, t));
    g.back() = 0;
    double e = 0;
    for (std::size_t I = 0; I < N; ++I) e += H[I] * (-0.5 * cfg.rho * S.dt * S.dt / 4 * g[I] * g[I] + sig[I] * sig[I] / (2 * cfg.E));
    return e;
  }
  double work_leapfrog(const Vec& v_half, double t0, double t1) const {  // the step t0 → t1
    const double p0 = p(cfg, t0), p1 = p(cfg, t1);
    double response = 0;
    for (std::size_t I = 0; I < S.p_weight.size(); ++I) response += H[I] * S.p_weight[I] * v_half[I];
    return S.dt * cfg.rho / 2 * (p0 + p1) * response + H[0] * (p1 * p1 - p0 * p0) / (2 * cfg.E);
  }
  // Level n: books the step that led to it; false when the energy grew past the guard.
  bool book(Result& R, std::size_t n, double t, const Vec& v, const Vec& sigma) {
    double energy = NAN, W = 0;
    if (riemann) {
      energy = n == 0 || n == steps || !S.viscous.empty() ? energy_plain(v, sigma) : energy_prev + rk_change;
      W = step_work;
      step_work = 0;
    } else if (n == 0) {
      energy = energy_at_rest(sigma, t);
    } else {
      W = work_leapfrog(v, t - S.dt, t);
      if (per_step || n == steps || n % 32 == 0) energy = energy_leapfrog(v, sigma, t);
    }
    if (n == 0) R.energy_start = energy_prev = energy;
    R.work += W;
    if (n > 0 && energy == energy) {
      if (per_step) R.least_step = std::min(R.least_step, W - (energy - energy_prev));
      energy_prev = energy;
      if (energy > 2 * (std::abs(R.energy_start) + std::max(R.work, 0.0))) return false;
    }
    if (n == steps) {
      R.energy_end = energy;
      R.dissipated = R.work - (R.energy_end - R.energy_start);
    }
    return true;
  }
};

// What run() records at each level n = 0..steps: the growth guards, the energy ledger, the
// history at the probe against the exact solutions, and the snapshots.
struct Recorder {
  const System& S;
  const Config& cfg;
  const std::size_t N, steps;
  Result R;
  std::size_t i = 0;  // the probe lies between the values i and i + 1,
  double theta = 0;   // at the fraction theta of the way
  Modal modal;
  std::vector<std::size_t> snap_steps;
  bool staggered;
  std::vector<Snapshot> pending;  // leapfrog: v^n is the mean of v^{n−1/2} and v^{n+1/2}
  Ledger ledger;
  double err = 0, err_modal = 0, norm = 0, energy_after_pulse = 0;
  const double limit;
  std::function<void(std::size_t)> on_level;

  Recorder(const System& S_, std::size_t steps_, const std::function<void(std::size_t)>& on_level_)
      : S(S_), cfg(S_.cfg), N(S_.cfg.n), steps(steps_), modal(S_.cfg, S_.cfg.probe, S_.cfg.modes),
        staggered(S_.cfg.integrator == sph::Integrator::leapfrog && !is_riemann(S_.cfg)),
        ledger(S_, steps_, staggered), limit(S_.cfg.blowup * std::abs(S_.cfg.p0)), on_level(on_level_) {
    R.x = S.upwind ? riemann_centres(S) : S.x;  // riemann's values are its cells' averages
    R.dt = S.dt;
    R.ledger = ledger.on();
    // The probe: linear interpolation between the values i and i + 1 around it; before the first
    // value (riemann's first cell centre lies past x = 0) the first, after the last the last.
    const std::size_t above = std::size_t(std::upper_bound(R.x.begin(), R.x.end(), cfg.probe) - R.x.begin());
    i = std::min(std::max<std::size_t>(above, 1), N - 1) - 1;
    theta = std::min(std::max((cfg.probe - R.x[i]) / (R.x[i + 1] - R.x[i]), 0.0), 1.0);
    for (double ts : cfg.snapshots) snap_steps.push_back(std::min(steps, std::size_t(std::llround(std::max(0.0, ts) / S.dt))));
  }

  bool stop(std::size_t n, double t, bool by_energy) {  // the run stops at level n
    R.blew_up = true;
    R.energy_grew = by_energy;
    R.blowup_step = n;
    R.blowup_time = t;
    return false;
  }
  // Growth: |σ| above the limit or not finite; for forward Euler also its energy.
  bool grown(std::size_t n, double largest, double t, const Vec& v, const Vec& sigma) {
    if (!(largest <= limit)) return true;  // nan: grown
    if (cfg.integrator == sph::Integrator::symplectic && !S.upwind && n % 32 == 0) return symplectic_grew(n, t, v, sigma);
    // Forward Euler multiplies each mode's energy by 1 + (ωΔt)² a step: at a small Δt it can stay
    // under the amplitude test for the whole run. The energy ½ Σ H (ρv² + σ²/E) (H: the cells) is
    // constant once the pulse is over, so growth past 1.5 times its value then stops the run too.
    if (cfg.integrator != sph::Integrator::euler || S.upwind || t < cfg.t_pulse) return false;
    double energy = 0;
    for (std::size_t I = 0; I < N; ++I)
      energy += (S.x[std::min(I + 1, N - 1)] - S.x[I == 0 ? 0 : I - 1]) * (cfg.rho * v[I] * v[I] + sigma[I] * sigma[I] / cfg.E);
    if (energy_after_pulse == 0) energy_after_pulse = energy;
    return energy > 1.5 * energy_after_pulse;
  }
  // Symplectic Euler (the kick, then the drift with the new v) keeps exactly, on a scheme skew in
  // H, Q = Σ H (ρv²/2 + σ²/2E) + (Δt/2) Σ ρ H v (D_σ σ/ρ), positive while Δt·ω_max < 2, up to the
  // work its ends do, which the bar's exact work bounds loosely (the scheme's own ends take in up
  // to 2.8 times as much at n = 3, about as much at n = 501): a run whose Q passes four times its
  // start plus the exact work has grown (the paper's ends, where |σ| was still below the
  // amplitude test).
  double q_start = NAN;
  bool symplectic_grew(std::size_t n, double t, const Vec& v, const Vec& sigma) {
    thread_local Vec rate;
    rate.assign(N, 0);
    S.apply_v(sigma, rate, 1, p(cfg, t));
    double q = 0;
    for (std::size_t I = 0; I < N; ++I)
      q += S.norm[I] * (cfg.rho * v[I] * v[I] / 2 + sigma[I] * sigma[I] / (2 * cfg.E) + S.dt / 2 * cfg.rho * v[I] * rate[I]);
    if (n == 0) q_start = q;
    if (!(q <= 4 * (std::abs(q_start) + exact_work(cfg, t)))) {
      R.energy_grew = true;
      return true;
    }
    return false;
  }
  // between: a level between the steps of one riemann sweep, whose σ at the probe's two particles
  // comes from the sweep (v, sigma are then the state at the sweep's end, and no branch that
  // reads them runs; max |σ| is the step's tally, σ_1 included).
  bool level(std::size_t n, double t, const Vec& v, const Vec& sigma, const double* between = nullptr) {
    const double s_i = between ? between[0] : sigma[i], s_i1 = between ? between[1] : sigma[i + 1];
    for (Snapshot& s : pending) {  // leapfrog's v^n, now that v^{n+1/2} is here
      for (std::size_t I = 0; I < N; ++I) s.v[I] = (s.v[I] + v[I]) / 2;
      R.snapshots.push_back(std::move(s));
    }
    pending.clear();
    // max |σ|: the drift that made this level found it while writing σ (no pass of its own), bar σ_1 = p(t)
    double largest = between ? S.sigma_max : std::max(S.sigma_max, std::abs(sigma[0]));
    if (!between && (n == 0 || S.sigma_max != S.sigma_max)) largest = max_abs(sigma);
    if (grown(n, largest, t, v, sigma)) return stop(n, t, R.energy_grew);
    if (R.ledger && !ledger.book(R, n, t, v, sigma)) return stop(n, t, true);
    R.max_bar = std::max(R.max_bar, largest);
    const double s = (1 - theta) * s_i + theta * s_i1, s_exact = sigma_images(cfg, cfg.probe, t);
    R.t.push_back(t);
    R.sigma.push_back(s);
    R.sigma_exact.push_back(s_exact);
    R.max_probe = std::max(R.max_probe, std::abs(s));
    err += std::abs(s - s_exact);
    norm += std::abs(s_exact);
    if (cfg.modes > 0) {
      R.sigma_modal.push_back(modal(t));
      err_modal += std::abs(R.sigma_modal.back() - s_exact);
    }
    for (std::size_t k = 0; k < snap_steps.size(); ++k)
      if (snap_steps[k] == n) (staggered && n > 0 ? pending : R.snapshots).push_back({t, sigma, v});
    R.steps = n;
    if (on_level) on_level(n);
    return true;
  }
  Result finish(const Vec& v) {
    if (!R.blew_up)
      for (Snapshot& s : pending) {  // the last level: v is complete
        s.v = v;
        R.snapshots.push_back(std::move(s));
      }
    R.l1 = norm > 0 ? err / norm : 0;
    R.l1_modal = norm > 0 ? err_modal / norm : 0;
    return std::move(R);
  }
};

}  // namespace

Result run(const System& S, std::size_t steps, const std::function<void(std::size_t)>& on_level) {
  // 1. The state at rest (σ_1 = p(0): the pulse starts at t = 0; riemann: p enters through the
  //    face at x = 0).
  Vec v(S.cfg.n, 0), sigma(S.cfg.n, 0);
  if (!is_riemann(S.cfg)) sigma[0] = p(S.cfg, 0);
  // 2. What each level records (the probe, the guards, the ledger, the snapshots).
  Recorder rec(S, steps, on_level);
  // 3. March Eq. 13: sph::march's kick–drift–kick, or riemann's own steps.
  if (S.upwind) {
    march_riemann(
        S, steps, rec.snap_steps, rec.i, v, sigma,
        [&](std::size_t n, double t, const Vec& v_, const Vec& s_, const double* between) {
          return rec.level(n, t, v_, s_, between);
        },
        [&](double sigma_max, double change, double work) {  // what the next level reads of a step
          S.sigma_max = sigma_max;
          rec.ledger.rk_change = change;
          rec.ledger.step_work += work;
        });
  } else {
    sph::march(S.cfg.integrator, S.fields(), 0, S.dt, steps, v, sigma,
               [&](std::size_t n, double t, const Vec& v_, const Vec& s_) { return rec.level(n, t, v_, s_); });
  }
  return rec.finish(v);
}

// --- What a run costs (bar.hpp says where the numbers come from) -----------------------------

Cost run_cost(const Config& cfg) {
  const double N = double(cfg.n);
  if (is_riemann(cfg)) return {3 + 400 / N, 0.3e-6 * N, 100 * N};
  const double W = cfg.method == "fd" ? 3 : double(ex::band_width(cfg.layout, cfg.n, cfg.h_ratio, cfg.kernel));
  const bool stencil = cfg.n >= cfg.fast_from && cfg.layout.uniform() && cfg.method != "sbp2" && W <= 11;
  // (sbp's own operator is counted with its construction)
  const double copies = (stencil || cfg.method == "fd" ? 1 : W <= 15 ? 3 : 4) - (own_ends(cfg) ? 1 : 0), viscous = cfg.viscosity > 0 ? 1 : 0;
  Cost c{(stencil ? 1 : 1 + 0.6 * W) + viscous * 0.9 * W + 400 / N, 0.17e-6 * W * N,
         N * (100 + copies * (8 * W + 8) + viscous * 12 * W)};
  if (own_ends(cfg)) {
    const ex::BuildCost b = own_ends_build_cost(cfg);
    c.build_seconds += b.seconds;
    c.bytes += b.bytes;
  }
  return c;
}

}  // namespace bar
