// The node's ~get_loggers and ~set_logger_level (rqt_logger_level), answered without rosconsole's
// backend calls. Debian 12's rosconsole 1.14 built against liblog4cxx 1.0 takes ownership of
// log4cxx's logger repository in ros::console::get_loggers (a raw pointer wrapped into a
// shared_ptr) and frees it when the call returns, so the node's next new log statement segfaults in
// log4cxx::LogManager::getLogger. roscpp advertises both services itself in ros::start(); this
// withdraws them and advertises the same services, which read and set the levels through log4cxx's
// own API (the repository is never owned) and tell rosconsole that levels changed.
#pragma once

#include <ros/ros.h>

#include <vector>

namespace uav_relay_planner {
namespace ros_bridge {

// Call once after ros::init and a NodeHandle exist; keep the returned servers for the node's life.
std::vector<ros::ServiceServer> replace_logger_services();

}  // namespace ros_bridge
}  // namespace uav_relay_planner
