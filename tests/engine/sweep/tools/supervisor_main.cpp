// test_sweep's stand-in for `sinew --headless sweep-task DIR --index I`: the real
// supervisor (supervise_sweep_task) over a given worker executable.
//   sweep_test_supervisor DIR INDEX WORKER
#include <cstdio>
#include <cstdlib>

#include "sweep/task_runner.hpp"

int main(int argc, char** argv) {
  if (argc != 4) {
    std::fprintf(stderr, "usage: sweep_test_supervisor DIR INDEX WORKER\n");
    return 2;
  }
  auto folder = sinew::open_sweep_folder(argv[1]);
  if (!folder) {
    std::fprintf(stderr, "%s\n", folder.error().message.c_str());
    return 2;
  }
  sinew::SuperviseOptions o;
  o.executable = argv[3];
  const sinew::TaskStatus s = sinew::supervise_sweep_task(*folder, std::atoi(argv[2]), o);
  return s.state == sinew::TaskState::kDone ? 0 : 1;
}
