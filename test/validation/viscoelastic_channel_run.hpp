#pragma once
// A run of config/scenes/viscoelastic_channel_2d.yaml as the Oldroyd-B channel of
// app/oldroyd_b_channel.hpp (or with further overrides, another model in the same
// channel), sampled for validation_viscoelastic_channel and its long companion: the fluid's mean
// velocity every kSample seconds, and over the steady window [kSteadyFrom, kEnd] the time
// averages of the mean velocity and of the first normal stress difference at the walls.
#include <chrono>
#include <cmath>
#include <string>
#include <vector>

#include "mps_sim/app/oldroyd_b_channel.hpp"
#include "mps_sim/scene/effect_registry.hpp"
#include "mps_sim/scene/scene.hpp"

namespace mps::test {

constexpr double kSample = 0.005;  // s between samples
constexpr double kEnd = 4.0;       // s
// The steady window [3, 4] s: the slowest mode of the start-up decays like exp(-2.23 t / s),
// to 1e-3 of its amplitude by 3 s; the series' own average over the window stands beside it.
constexpr double kSteadyFrom = 3.0;

struct ChannelRun {
  std::vector<double> t, mean_u;  // samples of the fluid's mean u_x
  double steady_mean = 0.0;       // mean u_x over the steady window
  double wall_n1 = 0.0;           // N1 at the walls over the steady window
  double wall_seconds = 0.0;      // of stepping
  std::string failure;            // empty if the run went to kEnd
};

// N1 = tau_xx - tau_yy at the walls: the means over the two particle rows nearest each wall
// (at l0 / 2 and 3 l0 / 2 from it, the lattice's rows), extrapolated linearly to the wall,
// 1.5 N1(l0 / 2) - 0.5 N1(3 l0 / 2), and averaged over both walls. For N1 ~ (h - s)^2 the
// extrapolation's own error is 0.75 (l0 / h)^2 relative.
inline double wall_first_normal_stress_difference(const World& w, double half_width) {
  const auto& p = w.particles;
  const auto& txx = p.scalar_field("tau_xx");
  const auto& tyy = p.scalar_field("tau_yy");
  double sum[2] = {0.0, 0.0};
  int count[2] = {0, 0};
  for (std::size_t i = 0; i < p.size(); ++i) {
    if (p.kind[i] != ParticleKind::Fluid) continue;
    const double rows_from_wall = (half_width - std::abs(p.position[i].y())) / w.spacing - 0.5;
    const long row = std::lround(rows_from_wall);
    if (row > 1 || std::abs(rows_from_wall - row) > 0.25) continue;
    sum[row] += txx[i] - tyy[i];
    ++count[row];
  }
  if (count[0] == 0 || count[1] == 0) return NAN;
  return 1.5 * sum[0] / count[0] - 0.5 * sum[1] / count[1];
}

inline ChannelRun run_channel(const OldroydBChannel& channel, double l0,
                              const std::vector<std::string>& extra = {}) {
  std::vector<std::string> overrides = channel.scene_overrides(l0);
  overrides.insert(overrides.end(), extra.begin(), extra.end());
  Scene scene =
      load_scene(std::string(MPS_SOURCE_DIR) + "/config/scenes/viscoelastic_channel_2d.yaml",
                 EffectRegistry::builtin(), overrides);
  World& w = *scene.world;
  ChannelRun run;
  run.t.push_back(0.0);
  run.mean_u.push_back(0.0);
  int steady_samples = 0;
  const auto start = std::chrono::steady_clock::now();
  try {
    for (int k = 1; k * kSample <= kEnd + 1e-9; ++k) {
      const double until = k * kSample;
      while (w.time < until - 1e-9) scene.stepper->step(until - w.time);
      run.t.push_back(w.time);
      run.mean_u.push_back(OldroydBChannel::mean_fluid_velocity(w));
      if (w.time >= kSteadyFrom - 1e-9) {
        run.steady_mean += run.mean_u.back();
        run.wall_n1 += wall_first_normal_stress_difference(w, channel.half_width);
        ++steady_samples;
      }
    }
  } catch (const SimulationFailure& e) {
    run.failure = e.what();
  }
  run.wall_seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  if (steady_samples > 0) {
    run.steady_mean /= steady_samples;
    run.wall_n1 /= steady_samples;
  }
  return run;
}

// The series' mean velocity at the run's sample times, and its average over the steady window
// (the same samples the run averages).
inline std::vector<double> exact_mean_velocity(const OldroydBChannel& channel,
                                               const std::vector<double>& times) {
  std::vector<double> u;
  for (const double t : times) u.push_back(channel.mean_velocity(t));
  return u;
}
inline double steady_window_average(const std::vector<double>& t, const std::vector<double>& u) {
  double sum = 0.0;
  int n = 0;
  for (std::size_t k = 0; k < t.size(); ++k) {
    if (t[k] >= kSteadyFrom - 1e-9) sum += u[k], ++n;
  }
  return n > 0 ? sum / n : NAN;
}

}  // namespace mps::test
