// The one error type for bad input (scenario, options, plan shape, mode name, YAML, requests).
#pragma once

#include <stdexcept>

namespace uav_relay_planner {

// Thrown for any invalid input; the message names the field and the rule broken.
class InputError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

}  // namespace uav_relay_planner
