// A look-at study from the command line (docs/basin.md): its rows record
// each draw as drawLookAt makes it, and ball bounds are refused.
#include <gtest/gtest.h>

#include "histvs_sim/studies/compare_study.hpp"
#include "histvs_sim/studies/study_runner.hpp"
#include "shell_support.hpp"

namespace {

using histvs::Vector6d;
using histvs::sim::drawLookAt;
using histvs::sim::lookAtOffset;

constexpr double kD = 0.6;  // the look-at-plane scenario's desired distance

}  // namespace

TEST(LookAtDraws, TheRowsRecordEachDrawAndTheCliRefusesBallBounds) {
  const auto dir = histvs::test::freshDir("look-at-test", "rows");
  const std::string cli = std::string(HISTVS_CLI) +
                          " study compare --quiet --no-plots --scenario look-at-plane --draws-kind look-at "
                          "--max-roll 45 --draws 3 --seed 4 --methods photometric --max-iterations 3";
  ASSERT_EQ(histvs::test::shell(cli + " --out " + dir.string() + " > /dev/null"), 0);
  const auto rows = histvs::sim::readRows((dir / "results.csv").string());
  ASSERT_EQ(rows.size(), 3u);
  for (const auto& r : rows) {
    const auto a = drawLookAt(4, std::stoi(histvs::sim::field(r, "draw")), kD, 1.0, 45);
    EXPECT_NEAR(std::stod(histvs::sim::field(r, "start_x_m")), a.position_m.x(), 1e-8);
    EXPECT_NEAR(std::stod(histvs::sim::field(r, "start_z_m")), a.position_m.z(), 1e-8);
    EXPECT_NEAR(std::stod(histvs::sim::field(r, "look_at_y_m")), a.look_at_m.y(), 1e-8);
    EXPECT_NEAR(std::stod(histvs::sim::field(r, "roll_deg")), a.roll_deg, 1e-6);
    const Vector6d init = lookAtOffset(a, kD);
    EXPECT_NEAR(std::stod(histvs::sim::field(r, "tx_m")), init(0), 1e-8);
  }
  EXPECT_EQ(histvs::test::shell(cli + " --max-translation 0.1 --out " + dir.string() + " 2>/dev/null"), 2);
  EXPECT_EQ(histvs::test::shell(std::string(HISTVS_CLI) +
                                " study compare --max-roll 30 --draws 1 --out " + dir.string() + " 2>/dev/null"),
            2);
}
