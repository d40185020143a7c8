// Replanner helpers without a master (ros_unit_tests): the eve estimate check and the move measure.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <string>

#include "uav_relay_planner/ros/conversions.h"
#include "uav_relay_planner/ros/replanner.h"

namespace urp = uav_relay_planner;
namespace rb = uav_relay_planner::ros_bridge;

namespace {

std::string refusal(const urp::EveEstimates& msg) {
  try {
    rb::eves_from_msg(msg, "map");
  } catch (const urp::InputError& e) {
    return e.what();
  }
  return "";
}

TEST(EveEstimates, AreCheckedNamingTheField) {
  urp::EveEstimates ok;
  ok.positions = {rb::to_point(1000, 100, 0), rb::to_point(500, -80, 0)};
  ok.uncertainty_radius_m = {20.0, 0.0};
  ASSERT_EQ(rb::eves_from_msg(ok, "map").size(), 2u);
  urp::EveEstimates bad = ok;
  bad.header.frame_id = "odom";
  EXPECT_NE(refusal(bad).find("eves.header.frame_id"), std::string::npos) << refusal(bad);
  bad = ok;
  bad.positions.clear();
  EXPECT_NE(refusal(bad).find("eves.positions"), std::string::npos) << refusal(bad);
  bad = ok;
  bad.positions[1].y = std::nan("");
  EXPECT_NE(refusal(bad).find("eves.positions[1]"), std::string::npos) << refusal(bad);
  bad = ok;
  bad.uncertainty_radius_m = {1.0};
  EXPECT_NE(refusal(bad).find("eves.uncertainty_radius_m"), std::string::npos) << refusal(bad);
  bad = ok;
  bad.uncertainty_radius_m[0] = -1.0;
  EXPECT_NE(refusal(bad).find("eves.uncertainty_radius_m[0]"), std::string::npos) << refusal(bad);
}

TEST(EveEstimates, TheLargestHorizontalMoveDecidesAReplan) {
  const std::vector<urp::Vec3> running{{1000, 100, 0}, {500, -80, 0}};
  EXPECT_DOUBLE_EQ(rb::largest_eve_move_m(running, running), 0.0);
  EXPECT_DOUBLE_EQ(rb::largest_eve_move_m(running, {{1000, 100, 50}, {530, -40, 0}}), 50.0);  // height ignored
  EXPECT_EQ(rb::largest_eve_move_m(running, {{1000, 100, 0}}), std::numeric_limits<double>::infinity());
}

}  // namespace
