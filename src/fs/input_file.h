// The small files a command reads whole (frame-stats files, plans, cut lists, grade files): the
// checks every reader runs before it reads one, as read_image's preflight does for images.
// Without them a FIFO blocks forever, /dev/zero is read until memory runs out, and a directory
// reads as empty.
#pragma once

#include <cstdint>
#include <string>

namespace otm {

// Read bounds (bytes): far above what the project writes (a frame-stats file is about 5 KB, a
// plan about 300 bytes per frame, a cut list a few bytes per cut, a grade file about 2 KB)
constexpr uint64_t kMaxJsonFileBytes = uint64_t(256) << 20;  // 256 MiB: a plan of about 800,000 frames
constexpr uint64_t kMaxCutListBytes = uint64_t(16) << 20;    // 16 MiB
constexpr uint64_t kMaxGradeFileBytes = uint64_t(16) << 20;  // 16 MiB: a curve grade's LUT included

// Throws otm::Error "LABEL: PATH: WHY" unless PATH is a regular file of at most max_bytes, WHY one of
//   "no such file", "is a directory; expected KIND", "is a FIFO (named pipe), not a regular file;
//   expected KIND", "is a device, not a regular file; expected KIND", "is N bytes, above the limit
//   of M for KIND", "cannot read (REASON)".
void check_input_file(const std::string& path, const std::string& label, const std::string& kind, uint64_t max_bytes);

// check_input_file, then the file's bytes. The file is opened without blocking and checked again
// through its descriptor, so a path swapped for a FIFO in between is refused too, and reading
// stops at max_bytes whatever the file grew to.
std::string read_input_file(const std::string& path, const std::string& label, const std::string& kind,
                            uint64_t max_bytes);

}  // namespace otm
