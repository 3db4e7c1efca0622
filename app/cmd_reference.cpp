// sinew --headless reference: the robot file's reference, generated from its field lists.
#include <cstdio>
#include <memory>
#include <string>

#include <CLI/CLI.hpp>

#include "cli_common.hpp"
#include "common/atomic_file.hpp"
#include "spec/robot_reference.hpp"

namespace sinew::cli {

std::function<int()> attach_reference(CLI::App& app) {
  auto out = std::make_shared<std::string>();
  app.add_option("--out", *out, "write it to this file (docs/robot-file.md) instead of standard output");
  return [out] {
    const std::string text = robot_file_reference();
    if (out->empty()) {
      std::fputs(text.c_str(), stdout);
      return static_cast<int>(kExitOk);
    }
    if (Status st = check_output_file(*out, "--out"); !st) return report_error("reference", st.error());
    if (Status st = write_file_atomic(*out, text); !st) return report_error("reference", st.error());
    std::printf("wrote %s\n", out->c_str());
    return static_cast<int>(kExitOk);
  };
}

}  // namespace sinew::cli
