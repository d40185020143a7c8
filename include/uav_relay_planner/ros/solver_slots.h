// How many plan_relay() calls the node runs at once (~max_concurrent_solves): a counting semaphore
// with the TimedLockable interface, so std::unique_lock takes a turn as it takes a mutex. The core
// keeps its solver state per call (its one global lock is around Debian's sequential MUMPS, taken
// only when a request selects it), so two solves on two free cores take about the time of one
// (relay_bench --concurrent 2).
#pragma once

#include <chrono>
#include <condition_variable>
#include <mutex>

namespace uav_relay_planner {
namespace ros_bridge {

class SolverSlots {
 public:
  explicit SolverSlots(int slots) : free_(slots), slots_(slots) {}
  SolverSlots(const SolverSlots&) = delete;
  SolverSlots& operator=(const SolverSlots&) = delete;

  void lock() {
    std::unique_lock<std::mutex> l(mutex_);
    freed_.wait(l, [this] { return free_ > 0; });
    --free_;
  }
  bool try_lock() {
    std::lock_guard<std::mutex> l(mutex_);
    if (free_ == 0) return false;
    --free_;
    return true;
  }
  template <class Rep, class Period>
  bool try_lock_for(const std::chrono::duration<Rep, Period>& wait) {
    std::unique_lock<std::mutex> l(mutex_);
    if (!freed_.wait_for(l, wait, [this] { return free_ > 0; })) return false;
    --free_;
    return true;
  }
  template <class Clock, class Duration>
  bool try_lock_until(const std::chrono::time_point<Clock, Duration>& until) {
    std::unique_lock<std::mutex> l(mutex_);
    if (!freed_.wait_until(l, until, [this] { return free_ > 0; })) return false;
    --free_;
    return true;
  }
  void unlock() {
    {
      std::lock_guard<std::mutex> l(mutex_);
      ++free_;
    }
    freed_.notify_one();
  }
  int slots() const { return slots_; }

 private:
  std::mutex mutex_;
  std::condition_variable freed_;
  int free_;
  const int slots_;
};

}  // namespace ros_bridge
}  // namespace uav_relay_planner
