#include "sweep/slurm.hpp"

#include <algorithm>
#include <cctype>
#include <filesystem>
#include <sstream>

#include "common/atomic_file.hpp"
#include "sweep/process.hpp"

namespace sinew {

namespace fs = std::filesystem;

namespace {

// a word for a shell script, in single quotes
std::string shell_quote(const std::string& s) {
  std::string q = "'";
  for (char c : s) q += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return q + "'";
}

std::string trim(const std::string& s) {
  size_t a = 0, b = s.size();
  while (a < b && std::isspace(static_cast<unsigned char>(s[a]))) ++a;
  while (b > a && std::isspace(static_cast<unsigned char>(s[b - 1]))) --b;
  return s.substr(a, b - a);
}

std::string jobs_file(const SweepFolder& folder) { return folder.dir + "/slurm/jobs.txt"; }

// "123_4" -> 4 (for job ids of this folder); -1 otherwise
int array_index_of(const std::string& id, const std::vector<std::string>& jobs) {
  const size_t u = id.find('_');
  if (u == std::string::npos) return -1;
  const std::string job = id.substr(0, u), rest = id.substr(u + 1);
  bool ours = false;
  for (const auto& j : jobs) ours = ours || j == job;
  if (!ours || rest.empty() || !std::isdigit(static_cast<unsigned char>(rest[0]))) return -1;
  size_t end = 0;
  while (end < rest.size() && std::isdigit(static_cast<unsigned char>(rest[end]))) ++end;
  if (end != rest.size()) return -1;  // "123_[0-5]": a pending range; squeue -r lists them one by one
  return std::stoi(rest);
}

}  // namespace

std::string slurm_array_ranges(const std::vector<int>& indices) {
  std::string s;
  for (size_t i = 0; i < indices.size();) {
    size_t j = i;
    while (j + 1 < indices.size() && indices[j + 1] == indices[j] + 1) ++j;
    if (!s.empty()) s += ",";
    s += std::to_string(indices[i]);
    if (j > i) {
      s += '-';
      s += std::to_string(indices[j]);
    }
    i = j + 1;
  }
  return s;
}

std::string sbatch_path(const SweepFolder& folder) { return folder.dir + "/sweep.sbatch"; }

std::string sbatch_script(const SweepFolder& folder, const std::vector<int>& indices, const SlurmOptions& o) {
  std::ostringstream s;
  std::string array = slurm_array_ranges(indices);
  if (o.throttle > 0) {
    array += '%';
    array += std::to_string(o.throttle);
  }
  std::string name;
  for (char c : "sinew-" + folder.name()) name += std::isalnum(static_cast<unsigned char>(c)) || c == '-' || c == '_' ? c : '_';
  s << "#!/bin/bash\n"
    << "# A Sinew sweep as a Slurm job array, written by `sinew --headless sweep --slurm`.\n"
    << "# " << folder.size() << " tasks in the sweep; this array runs the " << indices.size()
    << " still to run. Array index i is task i of " << folder.dir << "/sweep.json (the same on every machine).\n"
    << "# Edit freely, then submit:  sbatch " << sbatch_path(folder) << "\n"
    << "# Progress:  sinew --headless sweep-status " << folder.dir << "\n"
    << "# The folder must be on a file system every node shares; every task writes only inside it.\n"
    << "#SBATCH --job-name=" << name << "\n"
    << "#SBATCH --array=" << array << "\n"
    << "#SBATCH --ntasks=1\n"
    << "#SBATCH --cpus-per-task=" << o.cpus_per_task << "\n"
    << "#SBATCH --output=" << folder.dir << "/slurm/%A_%a.out\n";
  if (!o.partition.empty()) s << "#SBATCH --partition=" << o.partition << "\n";
  if (!o.time_limit.empty()) s << "#SBATCH --time=" << o.time_limit << "\n";
  if (!o.memory.empty()) s << "#SBATCH --mem=" << o.memory << "\n";
  for (const std::string& line : o.extra) {
    const std::string t = trim(line);
    if (t.rfind("#SBATCH", 0) == 0) s << t << "\n";
    else s << "#SBATCH " << t << "\n";
  }
  s << "\n"
    << "# one thread per task: the sweep's parallelism is the array\n"
    << "export OMP_NUM_THREADS=1 OPENBLAS_NUM_THREADS=1\n"
    << "SINEW=" << shell_quote(o.executable) << "\n"
    << "DIR=" << shell_quote(folder.dir) << "\n"
    << "exec \"$SINEW\" --headless sweep-task \"$DIR\" --index \"$SLURM_ARRAY_TASK_ID\"\n";
  return s.str();
}

Result<std::string> submit_sbatch(const SweepFolder& folder) {
  if (!program_in_path("sbatch"))
    return Error::invalid("sbatch is not in PATH: submit " + sbatch_path(folder) + " on a machine of the cluster");
  auto out = run_command({"sbatch", "--parsable", sbatch_path(folder)});
  if (!out) return out.error();
  if (!out->exit.succeeded())
    return Error::io("sbatch " + sbatch_path(folder) + " failed (" + describe(out->exit) + "): " + trim(out->err + out->out));
  std::string id = trim(out->out);
  if (const size_t semi = id.find(';'); semi != std::string::npos) id = id.substr(0, semi);  // "id;cluster"
  if (id.empty() || !std::all_of(id.begin(), id.end(), [](char c) { return std::isdigit(static_cast<unsigned char>(c)); }))
    return Error::io("sbatch printed no job id: " + trim(out->out + out->err));
  std::string jobs;
  if (auto old = read_file(jobs_file(folder))) jobs = *old;
  jobs += id + "\n";
  if (Status st = write_file_atomic(jobs_file(folder), jobs); !st) return st.error();
  return id;
}

std::vector<std::string> submitted_jobs(const SweepFolder& folder) {
  std::vector<std::string> jobs;
  auto text = read_file(jobs_file(folder));
  if (!text) return jobs;
  std::istringstream in(*text);
  for (std::string line; std::getline(in, line);)
    if (!trim(line).empty()) jobs.push_back(trim(line));
  return jobs;
}

std::vector<int> tasks_in_slurm(const SlurmView& view) {
  std::vector<int> out;
  for (const auto& [index, state] : view.states)
    for (const char* live : {"PENDING", "RUNNING", "CONFIGURING", "COMPLETING", "SUSPENDED", "REQUEUED", "RESIZING"})
      if (state == live) out.push_back(index);
  return out;
}

SlurmView query_slurm(const SweepFolder& folder) {
  SlurmView v;
  const std::vector<std::string> jobs = submitted_jobs(folder);
  if (jobs.empty()) return v;
  std::string list;
  for (const auto& j : jobs) list += (list.empty() ? "" : ",") + j;
  // sacct first (finished tasks too, where accounting is on), then squeue (live state wins)
  if (program_in_path("sacct")) {
    auto out = run_command({"sacct", "-n", "-X", "-P", "-j", list, "-o", "JobID,State"});
    if (out && out->exit.succeeded()) {
      std::istringstream in(out->out);
      for (std::string line; std::getline(in, line);) {
        const size_t bar = line.find('|');
        if (bar == std::string::npos) continue;
        const int index = array_index_of(trim(line.substr(0, bar)), jobs);
        if (index >= 0) v.states[index] = trim(line.substr(bar + 1));
      }
      v.queried = true;
    } else {
      v.note = "sacct gave nothing (no accounting on this cluster)";
    }
  }
  if (!program_in_path("squeue")) {
    v.note += std::string(v.note.empty() ? "" : "; ") + "squeue is not in PATH";
    return v;
  }
  auto out = run_command({"squeue", "-h", "-r", "-j", list, "-o", "%i %T"});
  if (!out || !out->exit.succeeded()) {
    // squeue fails for ids it no longer knows: the jobs have ended
    v.note += std::string(v.note.empty() ? "" : "; ") + "squeue: " + (out ? trim(out->err) : out.error().message);
    return v;
  }
  v.queried = true;
  std::istringstream in(out->out);
  for (std::string line; std::getline(in, line);) {
    std::istringstream words(line);
    std::string id, state;
    words >> id >> state;
    const int index = array_index_of(id, jobs);
    if (index >= 0) v.states[index] = state;
  }
  return v;
}

}  // namespace sinew
