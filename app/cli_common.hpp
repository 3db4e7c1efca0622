#pragma once
// Pieces every `sinew --headless` command shares: exit codes, error printing,
// output-path checks, number formatting and wall-clock timing.
#include <chrono>
#include <functional>
#include <string>

#include "common/result.hpp"

namespace CLI {
class App;
}

namespace sinew::cli {

// process exit codes of every command
enum ExitCode : int {
  kExitOk = 0,        // the job succeeded
  kExitFailed = 1,    // the job ran but failed (diverged, meshing failed, a derivative check failed)
  kExitBadInput = 2,  // bad arguments or an invalid / unreadable input file
};

// invalid input and unreadable files are the user's input (2); meshing, solver and internal failures are the job's (1)
int exit_code_for(ErrorCode code);

// prints "sinew <command>: error: <message>" to stderr and returns the exit code for it
int report_error(const std::string& command, const Error& error);
int report_error(const std::string& command, const std::string& message, int exit_code);

// the folder of an output file must exist, and the path must not be a folder;
// `what` names the option in the message (e.g. "--out")
Status check_output_file(const std::string& path, const std::string& what);
// creates the folder if needed
Status ensure_output_folder(const std::string& path, const std::string& what);

}  // namespace sinew::cli
namespace sinew {
struct RobotSpec;
}
namespace sinew::cli {
// a robot about to be written at `out` (a copy of one read from `spec.base_dir`): its body's
// relative file paths rewritten to resolve from the new file's folder (absolute ones stay)
void relocate_body_paths(RobotSpec& spec, const std::string& from_dir, const std::string& out);

// printf-style formatting into a std::string
std::string format(const char* fmt, ...) __attribute__((format(printf, 1, 2)));

class Stopwatch {
 public:
  Stopwatch() : start_(std::chrono::steady_clock::now()) {}
  double seconds() const { return std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count(); }

 private:
  std::chrono::steady_clock::time_point start_;
};

// a headless command: `attach` adds the command's arguments to its (sub)app and
// returns the function that runs the command once parsing succeeded
struct Command {
  const char* name;
  const char* summary;
  std::function<int()> (*attach)(CLI::App& app);
};

// the commands, one file each (cmd_*.cpp)
std::function<int()> attach_simulate(CLI::App& app);
std::function<int()> attach_mesh(CLI::App& app);
std::function<int()> attach_check(CLI::App& app);
std::function<int()> attach_check_derivatives(CLI::App& app);
std::function<int()> attach_optimize(CLI::App& app);
std::function<int()> attach_plot(CLI::App& app);
std::function<int()> attach_play(CLI::App& app);
std::function<int()> attach_motors(CLI::App& app);
std::function<int()> attach_calibrate(CLI::App& app);
std::function<int()> attach_sweep(CLI::App& app);
std::function<int()> attach_sweep_task(CLI::App& app);
std::function<int()> attach_sweep_status(CLI::App& app);
std::function<int()> attach_sweep_collect(CLI::App& app);
std::function<int()> attach_reference(CLI::App& app);
std::function<int()> attach_rig(CLI::App& app);

}  // namespace sinew::cli
