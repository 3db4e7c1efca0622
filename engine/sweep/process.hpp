#pragma once
// Child processes for sweeps (POSIX): starting a task's process with its output in
// a file, waiting for it, and running a short command (sbatch, squeue) for its output.
#include <sys/types.h>

#include <string>
#include <vector>

#include "common/result.hpp"

namespace sinew {

// how a child ended
struct ProcessExit {
  int exit_code = -1;  // when it exited
  int signal = 0;      // when a signal ended it
  bool exited() const { return signal == 0 && exit_code >= 0; }
  bool succeeded() const { return exited() && exit_code == 0; }
};
// "exit code 3", "killed by signal 11 (Segmentation fault)"
std::string describe(const ProcessExit& e);
ProcessExit decode_wait_status(int status);

// starts argv[0] (a path, or a name looked up in PATH) with stdout and stderr going to
// `output_path` (truncated; "" for /dev/null) and stdin from /dev/null; the child gets
// SIGINT, SIGTERM and SIGPIPE at their defaults and an empty signal mask
Result<pid_t> spawn_process(const std::vector<std::string>& argv, const std::string& output_path);
// waits for a child (retrying on EINTR)
ProcessExit wait_process(pid_t pid);

// runs a command to its end, collecting what it printed
struct CommandOutput {
  ProcessExit exit;
  std::string out, err;
};
Result<CommandOutput> run_command(const std::vector<std::string>& argv);

// whether a program is found in PATH
bool program_in_path(const std::string& name);

// this process's executable (/proc/self/exe, resolved)
std::string self_executable();

}  // namespace sinew
