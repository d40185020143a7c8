// libFuzzer target: the PlanRequest -> planning job conversion and validation
// (ros_bridge::plan_input_from_request in src/ros/conversions.cpp), for the service and the action.
//
// Input: a serialized uav_relay_planner::PlanRequest, i.e. the bytes a service client sends (the
// PlanRelay request and the action goal each hold exactly one PlanRequest, so their bytes are the
// same; ROS serialization, as on the wire, without the 4-byte length header). read_request() reads
// the fields in PlanRequest.msg's order: update it when a field is added. Bytes that do not
// deserialize (a StreamOverrunException) are skipped. ENDPOINT_CURRENT is tried with and without a
// current position.
//
// Contract checked: every request is either turned into a job that passes validate() again or
// rejected with an InputError with a non-empty message. Any other exception, a crash, a sanitizer
// report, a leak or a hang is a finding (the process aborts).
#include <ros/serialization.h>

#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <optional>
#include <string>

#include "uav_relay_planner/PlanRequest.h"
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
// not of the code under test. Only strings and arrays are read through this stream (their uint32 is
// a length, and every element takes at least one byte, so a valid message never trips the check);
// the header's seq and the times are read through the plain IStream.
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

bool read_request(const uint8_t* data, size_t size, urp::PlanRequest& r) {
  if (size > UINT32_MAX) return false;
  BoundedIStream s(const_cast<uint8_t*>(data), static_cast<uint32_t>(size));
  rs::IStream& raw = s;  // fixed-size fields: a uint32 there is a value, not a length
  try {
    raw.next(r.header.seq);
    raw.next(r.header.stamp);
    s.next(r.header.frame_id);
    raw.next(r.mission_start);
    raw.next(r.alice);
    raw.next(r.bob);
    s.next(r.eves);
    raw.next(r.start);
    raw.next(r.start_point);
    raw.next(r.end);
    raw.next(r.end_point);
    s.next(r.mode);
    s.next(r.overrides);
  } catch (const rs::StreamOverrunException&) {
    return false;  // malformed bytes: not a request
  }
  return true;
}

void check(const urp::PlanRequest& msg, const urp::ros_bridge::NodeDefaults& defaults,
           const std::optional<urp::Vec2>& current, const char* what) {
  urp::ros_bridge::PlanInput in;
  try {
    in = urp::ros_bridge::plan_input_from_request(msg, defaults, current);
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
  urp::PlanRequest msg;
  if (!read_request(data, size, msg)) return 0;
  check(msg, defaults, std::nullopt, "request");
  check(msg, defaults, urp::Vec2(250.0, -80.0), "request with a current position");
  return 0;
}
