#pragma once
// A sweep as a Slurm job array: DIR/sweep.sbatch, one array index per task still
// to run, each running `sinew --headless sweep-task DIR --index $SLURM_ARRAY_TASK_ID`.
// The script is plain and commented so it can be read and edited before it is
// submitted; its output files go to DIR/slurm/. DIR must be on a file system the
// nodes share (and sinew at the same path on them).
#include <map>
#include <string>
#include <vector>

#include "common/result.hpp"
#include "sweep/sweep_folder.hpp"

namespace sinew {

struct SlurmOptions {
  std::string executable;          // sinew, an absolute path the nodes can run
  std::string partition;           // #SBATCH --partition (empty: the cluster's default)
  std::string time_limit;          // #SBATCH --time, e.g. "00:30:00" (empty: the partition's default)
  int cpus_per_task = 1;           // #SBATCH --cpus-per-task
  int throttle = 0;                // array throttle %N: at most N tasks at once (0: no limit)
  std::string memory;              // #SBATCH --mem, e.g. "2G" (empty: the default)
  std::vector<std::string> extra;  // more lines, each "#SBATCH ..." or an option to make one of
};

// "0-5", "1,3-4,9": Slurm's --array syntax for sorted indices
std::string slurm_array_ranges(const std::vector<int>& indices);

// the job array script for `indices` (the tasks still to run)
std::string sbatch_script(const SweepFolder& folder, const std::vector<int>& indices, const SlurmOptions& options);
std::string sbatch_path(const SweepFolder& folder);  // DIR/sweep.sbatch

// sbatch --parsable DIR/sweep.sbatch; returns the job id and remembers it in DIR/slurm/jobs.txt
Result<std::string> submit_sbatch(const SweepFolder& folder);

// the job ids submitted for this folder (DIR/slurm/jobs.txt)
std::vector<std::string> submitted_jobs(const SweepFolder& folder);

// what Slurm says about the folder's array tasks: task index -> state (PENDING, RUNNING, ...),
// from squeue (and sacct where accounting is on); `note` says what could not be asked
struct SlurmView {
  bool queried = false;
  std::map<int, std::string> states;
  std::string note;
};
SlurmView query_slurm(const SweepFolder& folder);
// the tasks Slurm still has (pending, running, ...): not to be run or submitted again
std::vector<int> tasks_in_slurm(const SlurmView& view);

}  // namespace sinew
