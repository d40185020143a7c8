// Reading an input file whole, safely: regular files only and at most a stated size, so a FIFO,
// /dev/zero, a directory or a huge file is a clear InputError instead of a hang or a memory blow-up.
#pragma once

#include <cstddef>
#include <string>

namespace uav_relay_planner {

// The largest scenario YAML and plan.csv the tools read (README "Limits and failure behaviour").
// A 20000-slot plan.csv is about 4 MiB; a scenario with every limit at its maximum far less.
constexpr std::size_t kMaxInputFileBytes = 64u << 20;  // 64 MiB

// The file's bytes. `what` names the file's role in messages ("scenario", "plan.csv"). Throws
// InputError "<path>: ..." when the file is missing or unreadable, is not a regular file (a
// directory, FIFO, device or socket; symlinks are followed), or holds more than max_bytes.
// Never blocks on a FIFO: it is opened non-blocking and refused.
std::string read_regular_file(const std::string& path, const std::string& what,
                              std::size_t max_bytes = kMaxInputFileBytes);

}  // namespace uav_relay_planner
