// Replanner helpers without a master (ros_unit_tests): the eve estimate check, the move measure
// and the odometry velocity.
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
  ok.eves = {rb::to_point(1000, 100, 0), rb::to_point(500, -80, 0)};
  ok.eve_uncertainty_radius_m = {20.0, 0.0};
  const rb::EveSet set = rb::eves_from_msg(ok, "map");
  ASSERT_EQ(set.eves.size(), 2u);
  EXPECT_EQ(set.radius_m, ok.eve_uncertainty_radius_m);
  urp::EveEstimates bad = ok;
  bad.header.frame_id = "odom";
  EXPECT_NE(refusal(bad).find("eves.header.frame_id"), std::string::npos) << refusal(bad);
  bad = ok;
  bad.eves.clear();
  EXPECT_NE(refusal(bad).find("eves.eves"), std::string::npos) << refusal(bad);
  bad = ok;
  bad.eves[1].y = std::nan("");
  EXPECT_NE(refusal(bad).find("eves.eves[1]"), std::string::npos) << refusal(bad);
  bad = ok;
  bad.eve_uncertainty_radius_m = {1.0};
  EXPECT_NE(refusal(bad).find("eves.eve_uncertainty_radius_m: must be empty or have one radius per eve"),
            std::string::npos)
      << refusal(bad);
  bad = ok;
  bad.eve_uncertainty_radius_m[0] = -1.0;
  EXPECT_NE(refusal(bad).find("eves.eve_uncertainty_radius_m[0]"), std::string::npos) << refusal(bad);
  bad.eve_uncertainty_radius_m[0] = std::nan("");
  EXPECT_NE(refusal(bad).find("eves.eve_uncertainty_radius_m[0]"), std::string::npos) << refusal(bad);
}

TEST(EveEstimates, TheLargestHorizontalMoveOrRadiusChangeDecidesAReplan) {
  const rb::EveSet running{{{1000, 100, 0}, {500, -80, 0}}, {}};
  EXPECT_DOUBLE_EQ(rb::largest_eve_move_m(running, running), 0.0);
  EXPECT_DOUBLE_EQ(rb::largest_eve_move_m(running, {{{1000, 100, 50}, {530, -40, 0}}, {}}), 50.0);  // height ignored
  EXPECT_EQ(rb::largest_eve_move_m(running, {{{1000, 100, 0}}, {}}), std::numeric_limits<double>::infinity());
  // Only the uncertainty grows: eve 1 is now known to 80 m.
  EXPECT_DOUBLE_EQ(rb::largest_eve_move_m(running, {running.eves, {0.0, 80.0}}), 80.0);
}

// A body-frame twist (REP-105: in child_frame_id) is turned into the world frame by the pose.
TEST(Odometry, VelocityIsTurnedIntoTheWorldFrame) {
  nav_msgs::Odometry odom;
  odom.header.frame_id = "map";
  odom.child_frame_id = "base_link";
  odom.pose.pose.orientation.z = std::sin(M_PI / 4);  // yaw 90 degrees: body x is world north
  odom.pose.pose.orientation.w = std::cos(M_PI / 4);
  odom.twist.twist.linear.x = 10.0;
  const urp::Vec2 v = rb::odom_velocity_mps(odom, "map");
  EXPECT_NEAR(v.x(), 0.0, 1e-12);
  EXPECT_NEAR(v.y(), 10.0, 1e-12);
  odom.child_frame_id = "map";  // a twist in the world frame is taken as is
  EXPECT_NEAR(rb::odom_velocity_mps(odom, "map").x(), 10.0, 1e-12);
  odom.child_frame_id = "base_link";
  odom.header.frame_id = "odom";
  EXPECT_THROW(rb::odom_velocity_mps(odom, "map"), urp::InputError);
  odom.header.frame_id = "map";
  odom.twist.twist.linear.y = std::nan("");
  EXPECT_THROW(rb::odom_velocity_mps(odom, "map"), urp::InputError);
}

}  // namespace
