#pragma once
// The robot file's reference (docs/robot-file.md), generated from the field lists of
// spec/robot_spec.hpp and spec/gait_spec.hpp, so that it cannot drift from the reader:
// `sinew --headless reference --out docs/robot-file.md` writes it, and a test fails when
// the shipped page differs from what this build would write.
#include <string>

namespace sinew {

std::string robot_file_reference();

}  // namespace sinew
