// Atomic file writes: the bytes go to a temporary file beside the target, are flushed to disk,
// and the temporary is renamed over the target, so a crash leaves either the old file or the new
// one, never a torn one. Every output file of orthorl is written this way.
#pragma once

#include <string>
#include <string_view>

namespace orthorl {

void atomic_write_file(const std::string& path, std::string_view bytes);
// The whole file; throws std::invalid_argument naming the path when it cannot be read.
std::string read_file(const std::string& path);

}  // namespace orthorl
