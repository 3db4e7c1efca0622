#pragma once
// Atomic file writes: write a temporary file beside the target, flush it to
// disk, then rename it over the original, so a crash or a full disk leaves
// either the old or the new content, never a torn file.
#include <string>
#include <string_view>

#include "common/result.hpp"

namespace sinew {

Status write_file_atomic(const std::string& path, std::string_view content);
Result<std::string> read_file(const std::string& path);

}  // namespace sinew
