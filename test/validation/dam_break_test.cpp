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
// What was measured and why the tolerances are what they are:
//  - The simulated front leads the experiment: Z is 12-22 % ahead for T < 1.6, 8 % at T = 2.5,
//    3 % at T = 2.95; as a time shift, the simulation reaches the measured Z between 0.07 and
//    0.31 in T earlier (mean 0.22). This is the known behaviour of 2D particle simulations against
//    this experiment: the experiment's column is released by removing a gate, which takes a
//    finite time and retards the start, and the real floor has friction; the simulation starts
//    instantly on a slip-free (inviscid-like) floor. It is not a resolution effect: a run at
//    l0 = 0.0125 m (dt = 0.5 ms, the same Courant number) is within 1.4-4.5 % of the l0 = 0.025 m
//    run and leads the experiment by 0.16-0.33 in T. Tolerances: the time lead must lie in
//    [-0.1, 0.4] at every point, the relative Z error in [-5 %, +25 %], and the last point before
//    the wall (T = 2.95) within 8 %; the two resolutions must agree within 7 %.
//  - Arrival at the far wall: the front is within l0 of the wall (Z >= 3.95) at t = 0.341 s
//    (coarse) and 0.332 s (fine); Martin & Moyce's fronts pass Z = 4 at T ~ 3.2-3.25, t ~ 0.36 s
//    (linear interpolation of their last points). Window: 0.30 s <= t <= 0.40 s.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <iostream>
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
  EXPECT_LT(kx, cols.size()) << "the scene lost its front_x probe";
  Front f;
  for (const auto& row : run.probe_rows()) {
    const double t = row[0];
    const double Z = (row[kx] + 0.5 * l0) / kA;
    f.T.push_back(t * std::sqrt(2.0 * kG / kA));
    f.Z.push_back(Z);
    if (f.arrival_time < 0.0 && Z >= 3.95) f.arrival_time = t;
  }
  return f;
}

void compare_with_experiment(const Front& f, const char* label) {
  double max_lead = -1e9, min_lead = 1e9;
  for (const auto* set : {&kMartinMoyce1125, &kMartinMoyce225}) {
    for (const auto& p : *set) {
      const double Zs = f.at(p.T);
      const double rel = Zs / p.Z - 1.0;
      const double lead = p.T - f.time_of(p.Z);  // > 0: the simulation is ahead
      max_lead = std::max(max_lead, lead);
      min_lead = std::min(min_lead, lead);
      std::cout << "[dam break " << label << "] T = " << p.T << ": Z exp " << p.Z << ", sim " << Zs
                << " (" << 100 * rel << " %), time lead " << lead << "\n";
      EXPECT_GT(rel, -0.05) << "T = " << p.T;
      EXPECT_LT(rel, 0.25) << "T = " << p.T;
      EXPECT_GT(lead, -0.1) << "T = " << p.T;
      EXPECT_LT(lead, 0.4) << "T = " << p.T;
    }
  }
  // Late in the run (T = 2.95, Z = 3.73) the start-up delay of the experiment matters least.
  EXPECT_NEAR(f.at(2.950) / 3.728, 1.0, 0.08);
  std::cout << "[dam break " << label << "] time lead in [" << min_lead << ", " << max_lead
            << "], arrival at the far wall t = " << f.arrival_time << " s\n";
  EXPECT_GE(f.arrival_time, 0.30);
  EXPECT_LE(f.arrival_time, 0.40);
}

TEST(DamBreak2D, FrontAgainstMartinMoyce) {
  const Front coarse = run_dam_break({});
  ASSERT_GT(coarse.T.size(), 400u);
  EXPECT_NEAR(coarse.Z.front(), 1.0, 1e-9);
  compare_with_experiment(coarse, "l0=0.025");
}

TEST(DamBreak2D, FinerRunAgreesAndAlsoLeadsTheExperiment) {
  const Front coarse = run_dam_break({});
  const Front fine = run_dam_break({"spacing=0.0125", "time_step={mode: fixed, dt: 0.0005}"});
  compare_with_experiment(fine, "l0=0.0125");
  for (double T = 0.5; T <= 2.95; T += 0.25) {
    EXPECT_NEAR(fine.at(T) / coarse.at(T), 1.0, 0.07) << "T = " << T;
  }
}

}  // namespace
}  // namespace mps
