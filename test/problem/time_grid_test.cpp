// One exact time grid: knots, phase switches, collocation points and output rows
// agree bit for bit wherever they denote the same instant.
#include <gtest/gtest.h>

#include <algorithm>

#include "vertebra/common/time_grid.h"
#include "vertebra/problem/gait.h"
#include "vertebra/problem/planning_problem.h"

namespace vertebra {
namespace {

TEST(TimeGrid, CanonicalTimeUnifiesTheSameInstant) {
  // The mismatch of round 1: k * dt, k / rate and cumulative sums differ in the last bits.
  EXPECT_NE(3 * 0.1, 30 / 100.0);
  EXPECT_NE(0.1 + 0.2, 0.3);
  EXPECT_EQ(CanonicalTime(3 * 0.1), CanonicalTime(30 / 100.0));
  EXPECT_EQ(CanonicalTime(0.1 + 0.2), 0.3);
  EXPECT_EQ(CanonicalTime(1.5000000000000002), 1.5);
  EXPECT_EQ(UniformSampleTimes(0.1, 3.0)[3], 0.3);
  // Off-grid times are left alone.
  EXPECT_EQ(CanonicalTime(0.123456789), 0.123456789);
}

TEST(TimeGrid, KnotsPhaseSwitchesAndCollocationPointsCoincide) {
  for (GaitType gait : AllGaits()) {
    if (gait == GaitType::kStand) continue;
    ProblemConfig config;
    config.gait = GaitName(gait);
    config.distance = 1.0;
    auto model = LoadRobot(config.robot);
    ASSERT_TRUE(model.ok());
    auto problem = PlanningProblem::Build(*model, config);
    ASSERT_TRUE(problem.ok()) << problem.status().message();
    const Trajectory& tr = (*problem)->trajectory();
    const std::vector<double>& knots = tr.base_position().node_times();
    std::vector<double> colloc;
    for (const auto& c : (*problem)->CollocationPoints()) colloc.push_back(c.t);
    const double T = tr.duration();
    int switches = 0;
    for (int i = 0; i < kNumFeet; ++i) {
      const ContactPhases& ph = tr.phases(i);
      for (int k = 1; k < ph.num_phases(); ++k) {
        const double s = ph.StartTime(k);
        ++switches;
        // Every switch is a knot and a collocation point, bit for bit, on the tick grid.
        EXPECT_TRUE(std::binary_search(knots.begin(), knots.end(), s)) << config.gait << " switch " << s;
        EXPECT_NE(std::find(colloc.begin(), colloc.end(), s), colloc.end()) << config.gait << " switch " << s;
        EXPECT_EQ(s, TickTime(NearestTick(s)));
        // A CSV row at the same instant (k / rate) is the same double.
        for (double rate : {100.0, 1000.0, 10000.0}) {
          const double k_rate = std::round(s * rate);
          if (std::abs(k_rate / rate - s) < 1e-9) {
            EXPECT_EQ(CanonicalTime(k_rate / rate), s);
          }
        }
        // The two sides of a switch are different phases and different base pieces.
        EXPECT_NE(ph.PhaseAt(s, Side::kBefore), ph.PhaseAt(s, Side::kAfter));
        EXPECT_EQ(tr.base_position().Locate(s, Side::kBefore).piece + 1,
                  tr.base_position().Locate(s, Side::kAfter).piece);
      }
    }
    EXPECT_GT(switches, 0);
    EXPECT_EQ(knots.back(), T);
    // Inside every base piece the contact set is constant.
    for (size_t p = 0; p + 1 < knots.size(); ++p)
      for (int i = 0; i < kNumFeet; ++i)
        EXPECT_EQ(tr.phases(i).PhaseAt(knots[p], Side::kAfter), tr.phases(i).PhaseAt(knots[p + 1], Side::kBefore))
            << config.gait << " piece " << p;
  }
}

}  // namespace
}  // namespace vertebra
