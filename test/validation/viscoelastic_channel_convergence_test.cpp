// The Oldroyd-B channel of validation_viscoelastic_channel (viscoelastic_channel_test.cpp, whose
// header has the set-up and the reference) over three spacings, l0 = 2, 1 and 0.5 mm (10, 20 and
// 40 particle rows across), stress formulation, 4 s each: the error of the steady mean velocity
// (average over t in [3, 4] s against the series' average) must fall as l0 does.
// Label validation_long (about five minutes on one core, the 0.5 mm run most of it), outside
// the default test run (scripts/run_tests.sh excludes the label); run it with
//     cd build && ctest -L validation_long --output-on-failure
// Error budget: the spacing error is what is measured (+2.7 / +0.9 / +0.3 %: between first and
// second order, the wall's no-slip mirror and the stress extension being second order and the
// sliding rows' wobble of +-0.5 % at 10 rows averaging out over the window); the time error
// (below 0.1 %) and the series' own (1e-6) are negligible. Asserted: each error below the last
// (strictly falling), 4 % at 10 rows, 2 % at 20, 1 % at 40.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "viscoelastic_channel_run.hpp"

namespace {

TEST(OldroydBChannelConvergence, SteadyMeanErrorFallsWithTheSpacing) {
  const mps::OldroydBChannel channel;
  const double spacings[] = {0.002, 0.001, 0.0005};
  const double tolerances[] = {0.04, 0.02, 0.01};
  double last = INFINITY;
  for (int k = 0; k < 3; ++k) {
    const mps::test::ChannelRun run =
        mps::test::run_channel(channel, spacings[k], {"effects[2].formulation=stress"});
    ASSERT_TRUE(run.failure.empty()) << run.failure;
    const double exact =
        mps::test::steady_window_average(run.t, mps::test::exact_mean_velocity(channel, run.t));
    const double error = std::abs(run.steady_mean / exact - 1.0);
    std::printf(
        "l0 = %.4f m (%d rows): steady mean %.4f mm/s, exact %.4f, error %.2f %% (%.0f s)\n",
        spacings[k], static_cast<int>(std::lround(0.02 / spacings[k])), 1e3 * run.steady_mean,
        1e3 * exact, 100 * error, run.wall_seconds);
    EXPECT_LT(error, tolerances[k]) << "l0 = " << spacings[k];
    EXPECT_LT(error, last) << "l0 = " << spacings[k];
    last = error;
  }
}

}  // namespace
