// The one error type for bad input (scenario, options, plan shape, mode name, YAML, requests).
#pragma once

#include <stdexcept>
#include <string>

namespace uav_relay_planner {

// Thrown for any invalid input. It carries, as values, where the input came from (`source`: a
// file path, "--set", "overrides[2]"; empty when the caller knows), the field (`field`, a dotted
// path such as "vehicle.max_yaw_rate_radps" or "eves[1]"; empty for an error about the whole
// input, e.g. malformed YAML) and the rule broken. The edges (CLI, ROS) format it; nothing parses
// what() back into a field. what() is "source: field: rule" with the empty parts left out (a
// source that is a command-line flag, "--set", is followed by a space: "--set slot_s: rule").
class InputError : public std::runtime_error {
 public:
  InputError(std::string field, std::string rule, std::string source = "")
      : std::runtime_error(compose(source, field, rule)),
        field_(std::move(field)),
        rule_(std::move(rule)),
        source_(std::move(source)) {}
  // An error about no one field (malformed YAML, a request shape): the message is the rule.
  explicit InputError(const std::string& message) : InputError("", message) {}

  const std::string& field() const { return field_; }
  const std::string& rule() const { return rule_; }
  const std::string& source() const { return source_; }

  // True when the field is `key` or lies below it ("vehicle" covers "vehicle.setpoint_rate_hz",
  // "eves" covers "eves[2].position").
  bool about(const std::string& key) const {
    if (key.empty() || field_.size() < key.size() || field_.compare(0, key.size(), key) != 0) return false;
    return field_.size() == key.size() || field_[key.size()] == '.' || field_[key.size()] == '[';
  }
  // The same error with the field below `prefix` ("plan." + "initial_state.elapsed_s"), or with the
  // prefix replaced (`old_prefix` is dropped from the field's start when it is there).
  InputError under(const std::string& prefix, const std::string& old_prefix = "") const {
    std::string field = field_;
    if (!old_prefix.empty() && field.compare(0, old_prefix.size(), old_prefix) == 0) field = field.substr(old_prefix.size());
    return InputError(prefix + field, rule_, source_);
  }
  // The same error from `source`.
  InputError from(const std::string& source) const { return InputError(field_, rule_, source); }

 private:
  static std::string compose(const std::string& source, const std::string& field, const std::string& rule) {
    std::string out = source;
    // A command-line flag reads as typed: "--set slot_s: ...", not "--set: slot_s: ...".
    const bool flag = source.compare(0, 2, "--") == 0 && source.find(' ') == std::string::npos;
    if (!field.empty()) out += (out.empty() ? "" : flag ? " " : ": ") + field;
    if (!rule.empty()) out += (out.empty() ? "" : ": ") + rule;
    return out;
  }
  std::string field_;
  std::string rule_;
  std::string source_;
};

}  // namespace uav_relay_planner
