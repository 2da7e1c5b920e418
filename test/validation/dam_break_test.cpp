// 2D dam break (config/scenes/dam_break_2d.yaml): a water column a = 0.25 m wide and 2a high
// (Martin & Moyce's n^2 = 2) collapses in a tank 4a long. The surge front, in Martin & Moyce's
// variables Z = x_front / a and T = t sqrt(2 g / a), is compared with their experiment:
//   J. C. Martin and W. J. Moyce (1952), "Part IV. An experimental study of the collapse of liquid
//   columns on a rigid horizontal plane", Phil. Trans. R. Soc. Lond. A 244, 312-324, Fig. 3
//   (n^2 = 2, columns a = 1.125 in and a = 2.25 in). The numbers below are the values digitised
//   from that figure as distributed with PySPH (pysph/examples/db_exp_data.py, mm_data_1 and
//   mm_data_2); only the points before the far wall (Z < 3.8; the wall is at Z = 4) are used.
// The front is the largest x of a water particle plus l0/2 (a particle stands for an l0 x l0 cell,
// so Z = 1 at t = 0 exactly).
//
// The experiment starts late: its column is released by removing a gate, which takes a finite
// time, while the simulation starts at once (and on a slip floor). So the comparison fits one
// number, the experiment's gate delay dT (the simulated Z at T - dT against the measured Z at T,
// least squares over all nine points), and then asks every point to agree.
//  - The delay must be positive and below 0.4 (45 ms at this column, 15-22 ms at Martin & Moyce's
//    columns of 1.125 and 2.25 in), and the same at both resolutions within 0.05: it belongs to the
//    experiment, not to the grid. Measured: 0.234 (l0 = 0.025 m) and 0.260 (l0 = 0.0125 m).
//  - Error budget of each point after the shift: the digitised figure and the experiment's own
//    scatter, 2.5 % (the two column sizes differ by 2.1-2.3 % at the same T); the resolution,
//    4.5 % at l0 = 0.025 m (the largest difference from the run at half the spacing) and half of
//    it at l0 = 0.0125 m (first order); the floor friction of the experiment, which slows its
//    front late and which no shift removes, is inside these. Tolerances 7 % and 5 %. Measured:
//    within -6.6 ... +5.2 % (RMS 3.6 %) and -3.9 ... +3.9 % (RMS 2.3 %), the largest at the last
//    point, T = 2.95, where friction has acted longest.
//  - Arrival at the far wall (Z >= 3.95, the front within l0 of it): Martin & Moyce's fronts
//    pass Z = 4 at T = 3.20-3.25 (linear extrapolation of their last points); the simulated
//    arrival plus the fitted delay must lie within 0.1 of 3.225 (that spread plus the 0.08
//    between the two resolutions). Measured: 3.26 and 3.20.
//  - The two resolutions agree within 7 % at every T (measured 1.4-4.5 %).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <iostream>
#include <limits>
#include <string>
#include <vector>

#include "mps_sim/app/simulation_run.hpp"
#include "mps_sim/scene/scene.hpp"

namespace mps {
namespace {

constexpr double kA = 0.25;  // column width a, m
constexpr double kG = 9.81;

struct Point {
  double T, Z;
};
// Martin & Moyce (1952) Fig. 3, n^2 = 2 (see the header comment for the source of the digits).
const std::vector<Point> kMartinMoyce1125 = {
    {0.849, 1.245}, {1.212, 1.443}, {1.602, 1.884}, {2.283, 2.689}, {2.950, 3.728}};
const std::vector<Point> kMartinMoyce225 = {
    {0.832, 1.217}, {1.219, 1.474}, {1.997, 2.292}, {2.547, 2.995}};

struct Front {
  std::vector<double> T, Z;          // Z(T), sampled every step
  double arrival_time = -1.0;        // first t with Z >= 3.95
  double at(double T_query) const {  // linear interpolation
    auto it = std::lower_bound(T.begin(), T.end(), T_query);
    if (it == T.begin()) return Z.front();
    if (it == T.end()) return Z.back();
    const std::size_t k = static_cast<std::size_t>(it - T.begin());
    const double f = (T_query - T[k - 1]) / (T[k] - T[k - 1]);
    return Z[k - 1] + f * (Z[k] - Z[k - 1]);
  }
  // First time the front reaches Z_query (Z is not monotonic everywhere; first crossing).
  double time_of(double Z_query) const {
    for (std::size_t k = 1; k < Z.size(); ++k) {
      if (Z[k] >= Z_query) {
        const double f = (Z_query - Z[k - 1]) / (Z[k] - Z[k - 1]);
        return T[k - 1] + f * (T[k] - T[k - 1]);
      }
    }
    return T.back();
  }
};

Front run_dam_break(const std::vector<std::string>& overrides) {
  const auto registry = EffectRegistry::builtin();
  std::vector<std::string> o = overrides;
  o.push_back("output.probe_every=1");
  Scene scene =
      load_scene(std::string(MPS_SOURCE_DIR) + "/config/scenes/dam_break_2d.yaml", registry, o);
  const double l0 = scene.world->spacing;
  RunOptions options;
  options.duration = 0.42;
  SimulationRun run(scene, options);
  const RunSummary s = run.run();
  EXPECT_TRUE(s.completed) << s.failure;
  const auto& cols = run.probe_columns();
  const auto kx =
      static_cast<std::size_t>(std::find(cols.begin(), cols.end(), "front_x") - cols.begin());
  Front f;
  if (kx >= cols.size()) {
    ADD_FAILURE() << "the scene lost its front_x probe";
    return f;  // empty: the callers assert on its size
  }
  for (const auto& row : run.probe_rows()) {
    const double t = row[0];
    const double Z = (row[kx] + 0.5 * l0) / kA;
    f.T.push_back(t * std::sqrt(2.0 * kG / kA));
    f.Z.push_back(Z);
    if (f.arrival_time < 0.0 && Z >= 3.95) f.arrival_time = t;
  }
  return f;
}

// The gate delay dT that best aligns the simulated front with the experiment's (least squares
// of the relative Z error over all points, scanned in steps of 0.001).
double fitted_gate_delay(const Front& f) {
  double best = 0.0, best_cost = std::numeric_limits<double>::infinity();
  for (int k = 0; k <= 600; ++k) {
    const double delay = 0.001 * k;
    double cost = 0.0;
    for (const auto* set : {&kMartinMoyce1125, &kMartinMoyce225}) {
      for (const auto& p : *set) cost += std::pow(f.at(p.T - delay) / p.Z - 1.0, 2);
    }
    if (cost < best_cost) best_cost = cost, best = delay;
  }
  return best;
}

// Compares the front, shifted by the fitted gate delay, with every point; returns the delay.
double compare_with_experiment(const Front& f, const char* label, double tolerance) {
  const double delay = fitted_gate_delay(f);
  double sum2 = 0.0;
  int n = 0;
  for (const auto* set : {&kMartinMoyce1125, &kMartinMoyce225}) {
    for (const auto& p : *set) {
      const double rel = f.at(p.T - delay) / p.Z - 1.0;
      sum2 += rel * rel;
      ++n;
      std::cout << "[dam break " << label << "] T = " << p.T << ": Z exp " << p.Z << ", sim at T - "
                << delay << " " << f.at(p.T - delay) << " (" << 100 * rel << " %)\n";
      EXPECT_NEAR(rel, 0.0, tolerance) << "T = " << p.T << ", gate delay " << delay;
    }
  }
  const double arrival_T = f.arrival_time * std::sqrt(2.0 * kG / kA);
  std::cout << "[dam break " << label << "] gate delay " << delay << " ("
            << 1e3 * delay / std::sqrt(2.0 * kG / kA) << " ms here), RMS "
            << 100 * std::sqrt(sum2 / n) << " %, arrival at the far wall t = " << f.arrival_time
            << " s, T + delay = " << arrival_T + delay << "\n";
  EXPECT_GT(delay, 0.0) << "the experiment starts late, not early";
  EXPECT_LT(delay, 0.4);
  EXPECT_GT(f.arrival_time, 0.0) << "the front never reached the far wall";
  EXPECT_NEAR(arrival_T + delay, 3.225, 0.1) << "arrival at the far wall";
  return delay;
}

TEST(DamBreak2D, FrontAgainstMartinMoyce) {
  const Front coarse = run_dam_break({});
  ASSERT_GT(coarse.T.size(), 400u);
  EXPECT_NEAR(coarse.Z.front(), 1.0, 1e-9);
  compare_with_experiment(coarse, "l0=0.025", 0.07);
}

TEST(DamBreak2D, FinerRunAgreesWithTheSameGateDelay) {
  const Front coarse = run_dam_break({});
  const Front fine = run_dam_break({"spacing=0.0125", "time_step={mode: fixed, dt: 0.0005}"});
  ASSERT_GT(coarse.T.size(), 400u);
  ASSERT_GT(fine.T.size(), 800u);
  const double delay_coarse = fitted_gate_delay(coarse);
  const double delay_fine = compare_with_experiment(fine, "l0=0.0125", 0.05);
  EXPECT_NEAR(delay_fine, delay_coarse, 0.05) << "the gate delay belongs to the experiment";
  for (double T = 0.5; T <= 2.95; T += 0.25) {
    EXPECT_NEAR(fine.at(T) / coarse.at(T), 1.0, 0.07) << "T = " << T;
  }
}

}  // namespace
}  // namespace mps
