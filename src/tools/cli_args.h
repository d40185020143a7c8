// The tools' command-line flags, read one at a time: `--flag value` or `--flag=value`. Each tool
// keeps its own flags and error wording; this only splits and takes values.
#pragma once

#include <functional>
#include <stdexcept>
#include <string>

namespace uav_relay_planner {
namespace cli {

class FlagCursor {
 public:
  // `missing_value(flag)` reports a flag given without its value; it must not return (the tool's
  // usage error exits).
  FlagCursor(int argc, char** argv, std::function<void(const std::string& flag)> missing_value)
      : argc_(argc), argv_(argv), missing_value_(std::move(missing_value)) {}

  // Moves to the next argument; false after the last.
  bool next() {
    if (++i_ >= argc_) return false;
    raw_ = i_;
    flag_ = argv_[i_];
    value_.clear();
    inline_ = false;
    if (flag_.rfind("--", 0) == 0) {
      const auto eq = flag_.find('=');
      if (eq != std::string::npos) {
        value_ = flag_.substr(eq + 1);
        flag_ = flag_.substr(0, eq);
        inline_ = true;
      }
    }
    return true;
  }
  const std::string& flag() const { return flag_; }  // without an inline "=value"
  bool has_inline() const { return inline_; }        // written --flag=value
  std::string raw() const { return argv_[raw_]; }    // the argument as written
  // The inline value, else the next argument.
  std::string value() {
    if (inline_) return value_;
    if (i_ + 1 >= argc_) {
      missing_value_(flag_);
      throw std::logic_error("missing_value returned");  // it must exit
    }
    return argv_[++i_];
  }

 private:
  int argc_;
  char** argv_;
  std::function<void(const std::string&)> missing_value_;
  int i_ = 0;
  int raw_ = 0;
  std::string flag_, value_;
  bool inline_ = false;
};

}  // namespace cli
}  // namespace uav_relay_planner
