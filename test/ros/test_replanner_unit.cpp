// Replanner helpers without a master (ros_unit_tests): the eve estimate check, the move measure
// and the odometry velocity.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <optional>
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

// Issue 20 (2): an ~eves estimate belongs to the mission it was sent for. A new mission (another
// stamp, not a segment of the running one) drops it; replans and segments keep it; an estimate
// sent while no mission runs is not kept.
namespace estimate_rule {

urp::RelayPlan plan_at(double stamp_s, double continues_s = 0.0) {
  urp::RelayPlan p;
  p.header.stamp = ros::Time(stamp_s);
  if (continues_s > 0.0) p.continues = ros::Time(continues_s);
  return p;
}

TEST(MissionEstimate, BelongsToTheMissionItWasSentFor) {
  const rb::EveSet a_estimate{{{1000, -2000, 0}}, {}};
  rb::MissionEstimate book;
  std::optional<urp::RelayPlan> running;
  auto publish = [&](const urp::RelayPlan& p) {
    book.on_plan(running, p);
    running = p;
  };
  // Before any plan: not kept, so mission A does not inherit it.
  EXPECT_FALSE(book.on_estimate(running, a_estimate));
  publish(plan_at(100.0));
  EXPECT_FALSE(book.of(running)) << "an estimate sent before any plan steered a later mission";
  // Mission A's own estimate: kept through its replans (same stamp) and segments (continues).
  EXPECT_TRUE(book.on_estimate(running, a_estimate));
  ASSERT_TRUE(book.of(running));
  EXPECT_EQ(book.of(running)->eves[0], a_estimate.eves[0]);
  publish(plan_at(100.0));  // a replan of A
  EXPECT_TRUE(book.of(running));
  publish(plan_at(130.0, 100.0));  // a segment of A
  EXPECT_TRUE(book.of(running));
  publish(plan_at(160.0, 130.0));  // a segment of that segment
  EXPECT_TRUE(book.of(running));
  // Mission B (another stamp, continuing nothing): A's estimate is gone.
  publish(plan_at(500.0));
  EXPECT_FALSE(book.of(running)) << "mission B was replanned against mission A's estimate";
  // A plan that says it continues another (not the running) plan is a new mission too.
  EXPECT_TRUE(book.on_estimate(running, a_estimate));
  publish(plan_at(520.0, 100.0));
  EXPECT_FALSE(book.of(running));
  EXPECT_FALSE(rb::continues_mission(std::nullopt, plan_at(100.0)));
  EXPECT_TRUE(rb::continues_mission(plan_at(100.0), plan_at(100.0)));
  EXPECT_TRUE(rb::continues_mission(plan_at(100.0), plan_at(110.0, 100.0)));
  EXPECT_FALSE(rb::continues_mission(plan_at(100.0), plan_at(110.0)));
}

}  // namespace estimate_rule

// Issue 20 (4): stamps far apart must not throw ros's "Duration is out of dual 32-bit range"
// (a plan stamped 4e9 s poisoned every later replan and ENDPOINT_CURRENT request).
TEST(ReplannerClock, MissionTimeNeverThrowsForStampsFarApart) {
  const ros::Time now(1.7e9), far(4e9);
  double t = 0.0;
  EXPECT_NO_THROW(t = rb::mission_time_at_s(now, far, std::nullopt, 1.0));
  EXPECT_NEAR(t, -2.3e9, 1.0);
  urp::RelayState st;
  st.plan_stamp = ros::Time(1.7e9 - 10.0);
  st.header.stamp = ros::Time(1.7e9 - 0.5);
  st.t_s = 40.0;
  st.time_scale = 5.0;
  EXPECT_NEAR(rb::mission_time_at_s(now, st.plan_stamp, st, 1.0), 42.5, 1e-6);  // from the fresh state
  st.header.stamp = ros::Time(4.2e9);  // a state stamped far in the future: no throw, not fresh
  EXPECT_NEAR(rb::mission_time_at_s(now, st.plan_stamp, st, 1.0), 10.0, 1e-6);
  EXPECT_NEAR(rb::mission_time_at_s(now, st.plan_stamp, std::nullopt, 2.0), 20.0, 1e-6);  // the clock
  EXPECT_NEAR(rb::seconds_between(ros::Time(4294967295.0), ros::Time(0.0)), -4294967295.0, 1e-3);
}

// Issue 20 (4): the request's mission start is refused at the request, naming the field.
TEST(MissionStart, FarFromTheClockIsRefusedNamingTheField) {
  const ros::Time now(1.7e9);
  auto refusal = [&](const urp::PlanRequest& r) -> std::string {
    try {
      rb::check_mission_start(r, now);
    } catch (const urp::InputError& e) {
      return e.what();
    }
    return "";
  };
  urp::PlanRequest r;
  EXPECT_EQ(refusal(r), "");  // 0 and 0: the plan starts when it is ready
  r.mission_start = ros::Time(1.7e9 + 3600.0);
  EXPECT_EQ(refusal(r), "");
  r.mission_start = ros::Time(1.7e9 - 86000.0);
  EXPECT_EQ(refusal(r), "");
  for (double bad : {4e9, 4294967295.0, 1.7e9 + 86401.0, 1.0}) {
    r.mission_start = ros::Time(bad);
    const std::string why = refusal(r);
    EXPECT_EQ(why.rfind("mission_start: must be 0 or within 86400 s", 0), 0u) << bad << ": " << why;
  }
  r.mission_start = ros::Time();
  r.header.stamp = ros::Time(4e9);  // the mission start when mission_start is 0
  EXPECT_EQ(refusal(r).rfind("header.stamp", 0), 0u) << refusal(r);
}

// Issue 20 (5): odometry ages from its receipt, so a future or zero stamp still times out.
TEST(Odometry, AgeCountsFromReceiptForFutureAndZeroStamps) {
  const ros::Time received(1000.0), now(1006.0);
  EXPECT_NEAR(rb::odom_age_s(now, ros::Time(1000.0 + 1e6), received), 6.0, 1e-9);  // stamped in the future
  EXPECT_NEAR(rb::odom_age_s(now, ros::Time(), received), 6.0, 1e-9);              // stamp 0
  EXPECT_NEAR(rb::odom_age_s(now, ros::Time(990.0), received), 16.0, 1e-9);        // a late message: its stamp
  EXPECT_NEAR(rb::odom_age_s(ros::Time(1000.2), ros::Time(1000.1), received), 0.2, 1e-9);
  EXPECT_NO_THROW(rb::odom_age_s(now, ros::Time(4294967295.0), received));
}

// Issue 20 (5): a non-finite message is unusable (dropped at receipt, the last good one stays).
TEST(Odometry, NonFiniteMessagesAreUnusable) {
  nav_msgs::Odometry odom;
  odom.pose.pose.orientation.w = 1;
  odom.twist.twist.linear.x = 3;
  EXPECT_EQ(rb::odom_unusable(odom), "");
  odom.twist.twist.linear.y = std::nan("");
  EXPECT_NE(rb::odom_unusable(odom).find("odom.twist.twist.linear"), std::string::npos);
  odom.twist.twist.linear.y = 0;
  odom.child_frame_id = "base_link";
  odom.pose.pose.orientation.z = std::numeric_limits<double>::infinity();
  EXPECT_NE(rb::odom_unusable(odom).find("odom.pose.pose.orientation"), std::string::npos);
  odom.child_frame_id = "";  // a world-frame twist does not use the orientation
  EXPECT_EQ(rb::odom_unusable(odom), "");
}

// Issue 20 (5): a measured velocity more than 2 a slot_s off the kept path's last move cannot be
// followed by any first hop under the acceleration limit: the replan says why.
TEST(Odometry, VelocityOffThePathUnderAnAccelLimitIsExplained) {
  const urp::Vec2 flown(20.0, 0.0);
  EXPECT_EQ(rb::velocity_off_path(urp::Vec2(0.0, 40.0), flown, std::nullopt, 1.0), "");  // no limit
  EXPECT_EQ(rb::velocity_off_path(urp::Vec2(20.0, 9.9), flown, 5.0, 1.0), "");          // within 2 a slot_s = 10
  const std::string why = rb::velocity_off_path(urp::Vec2(20.0, 10.1), flown, 5.0, 1.0);
  EXPECT_NE(why.find("the odometry velocity (20, 10.1) m/s is 10.1 m/s off the plan's"), std::string::npos) << why;
  EXPECT_NE(why.find("max_accel_mps2 5"), std::string::npos) << why;
  EXPECT_NE(why.find("= 10 m/s"), std::string::npos) << why;
}

// Issue 21 item 2: the worker's queue keeps the newest estimate (counting the ones it replaced)
// and a closed-loop trigger beside it; estimates go first; a taken trigger frees its place.
TEST(TriggerQueue, TheNewestEstimateWinsAndNoneIsLostUnseen) {
  rb::TriggerQueue q;
  EXPECT_TRUE(q.empty());
  EXPECT_FALSE(q.take());
  auto set_at = [](double x) {
    rb::EveSet s;
    s.eves = {urp::Vec3(x, 0.0, 0.0)};
    return s;
  };
  EXPECT_EQ(q.offer_eves(set_at(1.0)), 0);
  q.offer_from_vehicle();
  EXPECT_EQ(q.offer_eves(set_at(2.0)), 1);
  EXPECT_EQ(q.offer_eves(set_at(3.0)), 1);
  const auto first = q.take();
  ASSERT_TRUE(first && first->eves);
  EXPECT_EQ(first->eves->eves[0].x(), 3.0) << "the newest estimate must win";
  EXPECT_EQ(first->superseded, 2) << "both older estimates were replaced by it";
  EXPECT_FALSE(first->from_vehicle);
  const auto second = q.take();
  ASSERT_TRUE(second);
  EXPECT_TRUE(second->from_vehicle) << "the closed-loop trigger waits beside the estimate";
  EXPECT_FALSE(second->eves);
  EXPECT_TRUE(q.empty());
  EXPECT_EQ(q.offer_eves(set_at(4.0)), 0) << "a taken trigger's place is free again";
}
