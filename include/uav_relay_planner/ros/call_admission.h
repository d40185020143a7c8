// Bounded waiting for the solver: every blocking call (~plan_relay and ~replan, whatever spinner
// thread it holds) takes a place; beyond one being solved plus ~max_waiting_requests waiting,
// a call is refused at once ("busy") instead of holding another thread. Triggers that do not
// block a thread (~eves estimates, the closed loop: replanner.h's worker) take no place.
#pragma once

#include <atomic>
#include <string>

namespace uav_relay_planner {
namespace ros_bridge {

class CallAdmission {
 public:
  explicit CallAdmission(int max_waiting_requests) : max_waiting_(max_waiting_requests) {}

  // A call's place while it lives; admitted() false: answer busy_message() and return.
  class Place {
   public:
    explicit Place(CallAdmission& a) : a_(a), admitted_(++a.in_progress_ <= a.max_waiting_ + 1) {}
    ~Place() { --a_.in_progress_; }
    Place(const Place&) = delete;
    Place& operator=(const Place&) = delete;
    bool admitted() const { return admitted_; }
    std::string busy_message() const {
      return "busy: " + std::to_string(a_.in_progress_.load() - 1) +
             " requests (plans and replans) are already being planned or waiting (~max_waiting_requests " +
             std::to_string(a_.max_waiting_) + "); try again later";
    }

   private:
    CallAdmission& a_;
    const bool admitted_;
  };

  int max_waiting_requests() const { return max_waiting_; }

 private:
  const int max_waiting_;
  std::atomic<int> in_progress_{0};
};

}  // namespace ros_bridge
}  // namespace uav_relay_planner
