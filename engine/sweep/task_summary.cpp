// A simulate task's summary (sweep/task_summary.hpp) through its field lists and the JSON archive.
#include "sweep/task_summary.hpp"

#include "common/atomic_file.hpp"

namespace sinew {

namespace {
constexpr const char* kFormat = "sinew-sweep-simulation";
}  // namespace

std::string simulation_summary_to_json(const SimulationSummary& s) {
  Json j = {{"format", kFormat}, {"version", kSimulationSummaryVersion}};
  j.update(write_fields(s));
  return j.dump(1) + "\n";
}

Status save_simulation_summary(const std::string& path, const SimulationSummary& s) {
  return write_file_atomic(path, simulation_summary_to_json(s));
}

Result<SimulationSummary> parse_simulation_summary(const std::string& text, const std::string& source) {
  Result<Json> j = parse_json_text(text, "the simulation summary");
  if (!j) return Error::invalid(source + ": " + j.error().message);
  return read_document(*j, kFormat, kSimulationSummaryVersion, "a simulate task's summary", source, SimulationSummary{});
}

Result<SimulationSummary> load_simulation_summary(const std::string& path) {
  auto text = read_file(path);
  if (!text) return text.error();
  return parse_simulation_summary(*text, path);
}

}  // namespace sinew
