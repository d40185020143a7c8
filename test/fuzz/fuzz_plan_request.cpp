// libFuzzer target: the service request / action goal -> planning job conversion and validation
// (ros_bridge::plan_input_from_request / plan_input_from_goal in src/ros/conversions.cpp).
//
// Input: a serialized uav_relay_planner::PlanRelayRequest, i.e. the bytes a service client sends
// (ROS serialization, as on the wire, without the 4-byte length header). Because the target
// deserializes with ros::serialization, it follows the .srv when fields are added. Bytes that do
// not deserialize (a StreamOverrunException) are skipped. The same bytes are also read as a
// PlanRelayGoal (the action goal has the same fields) and converted.
//
// Contract checked: every request is either turned into a job that passes validate() again or
// rejected with an InputError with a non-empty message. Any other exception, a crash, a sanitizer
// report, a leak or a hang is a finding (the process aborts).
#include <ros/serialization.h>

#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <string>

#include "uav_relay_planner/PlanRelay.h"
#include "uav_relay_planner/PlanRelayGoal.h"
#include "uav_relay_planner/planner.h"
#include "uav_relay_planner/ros/conversions.h"
#include "uav_relay_planner/model/scenario.h"

namespace urp = uav_relay_planner;
namespace rs = ros::serialization;

namespace {

[[noreturn]] void finding(const char* what, const std::string& detail) {
  std::fprintf(stderr, "fuzz_plan_request: FINDING: %s: %s\n", what, detail.c_str());
  std::abort();
}

// ros::serialization::IStream that refuses a length prefix longer than the bytes left. roscpp's
// vector deserializer resizes to the prefix before it checks the buffer, so 4 bytes claiming 2^32
// elements would allocate ~100 GB: that is a limit of roscpp (the transport caps a message at 1 GB),
// not of the code under test. Every uint32 in this message is a string or array length (its own
// fields are int32 / float64 / bool / uint8), and every element takes at least one byte, so a
// valid message never trips this check.
struct BoundedIStream : rs::IStream {
  BoundedIStream(uint8_t* data, uint32_t count) : rs::IStream(data, count) {}

  template <typename T>
  void next(T& t) {
    rs::deserialize(*this, t);
  }
  void next(uint32_t& len) {
    rs::deserialize(*this, len);
    if (len > getLength()) throw rs::StreamOverrunException("length prefix beyond the end of the buffer");
  }
};

template <typename Msg>
bool deserialize(const uint8_t* data, size_t size, Msg& msg) {
  if (size > UINT32_MAX) return false;
  BoundedIStream stream(const_cast<uint8_t*>(data), static_cast<uint32_t>(size));
  try {
    rs::Serializer<Msg>::read(stream, msg);
  } catch (const rs::StreamOverrunException&) {
    return false;  // malformed bytes: not a request
  }
  return true;
}

template <typename Msg, typename Convert>
void check(const uint8_t* data, size_t size, const urp::ros_bridge::NodeDefaults& defaults, Convert convert,
           const char* what) {
  Msg msg;
  if (!deserialize(data, size, msg)) return;
  urp::ros_bridge::PlanInput in;
  try {
    in = convert(msg, defaults);
  } catch (const urp::InputError& e) {
    if (std::string(e.what()).empty()) finding(what, "InputError with an empty message");
    return;
  } catch (const std::exception& e) {
    finding(what, std::string("exception other than InputError: ") + e.what());
  } catch (...) {
    finding(what, "non-std exception");
  }
  try {
    urp::validate(in.scenario);
    urp::validate(in.options);
    (void)urp::to_string(in.mode);
  } catch (const std::exception& e) {
    finding(what, std::string("an accepted request fails validate(): ") + e.what());
  }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  // The node's defaults when it runs without parameters: the built-in (paper) scenario, mode "ao".
  static const urp::ros_bridge::NodeDefaults defaults;
  check<uav_relay_planner::PlanRelayRequest>(
      data, size, defaults,
      [](const uav_relay_planner::PlanRelayRequest& r, const urp::ros_bridge::NodeDefaults& d) {
        return urp::ros_bridge::plan_input_from_request(r, d);
      },
      "request");
  check<uav_relay_planner::PlanRelayGoal>(
      data, size, defaults,
      [](const uav_relay_planner::PlanRelayGoal& g, const urp::ros_bridge::NodeDefaults& d) {
        return urp::ros_bridge::plan_input_from_goal(g, d);
      },
      "goal");
  return 0;
}
