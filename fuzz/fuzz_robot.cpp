// libFuzzer target: the robot-file loader (parse_robot_json, which ends with
// validate_robot). Property: whatever it accepts writes back to a file that reads
// back to the same text.
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <string>

#include "spec/robot_spec.hpp"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  sinew::Result<sinew::RobotSpec> spec = sinew::parse_robot_json(text);
  if (!spec) {
    if (spec.error().message.empty()) std::abort();  // every refusal says why
    return 0;
  }
  const std::string written = sinew::robot_to_json(*spec);
  sinew::Result<sinew::RobotSpec> again = sinew::parse_robot_json(written);
  if (!again || sinew::robot_to_json(*again) != written) {
    std::fprintf(stderr, "round trip failed: %s\n", again ? "text differs" : again.error().message.c_str());
    std::abort();
  }
  return 0;
}
