// The result file on the archive (common/json_archive.hpp): ResultRecord's field list
// (io/result_io.hpp) is the file; only the motors' columns are converted by hand, and the
// empty gait settings of older files are read as none.
#include "io/result_io.hpp"

#include <cstdio>

#include "common/atomic_file.hpp"
#include "io/controls_io.hpp"  // MotorControls: the result's controls are in the control-file format
#include "spec/robot_spec.hpp"

namespace sinew {
namespace {

constexpr const char* kFormat = "sinew-result";

}  // namespace

void archive_read(const Json& j, const std::string& path, MotorColumns<std::vector<std::string>, Eigen::MatrixXd>& out) {
  const Json& a = json_array(j, path);
  std::vector<MotorControls> motors(a.size());
  for (size_t m = 0; m < a.size(); ++m) read_fields_or_throw(a[m], json_index_path(path, m), motors[m]);
  const size_t K = motors.empty() ? 0 : motors[0].u.size();
  out.names.clear();
  out.u.resize(static_cast<Eigen::Index>(K), static_cast<Eigen::Index>(motors.size()));
  out.u_post.resize(out.u.rows(), out.u.cols());
  for (size_t m = 0; m < motors.size(); ++m) {
    const std::vector<double>& u = motors[m].u;
    const std::vector<double>& post = motors[m].u_post ? *motors[m].u_post : u;
    if (u.size() != K || post.size() != K)
      archive_fail(json_index_path(path, m), "every motor needs the same number of steps (" + std::to_string(K) + ")");
    out.names.push_back(motors[m].name);
    for (size_t k = 0; k < K; ++k) {
      out.u(static_cast<Eigen::Index>(k), static_cast<Eigen::Index>(m)) = u[k];
      out.u_post(static_cast<Eigen::Index>(k), static_cast<Eigen::Index>(m)) = post[k];
    }
  }
}

Json archive_write(const MotorColumns<const std::vector<std::string>, const Eigen::MatrixXd>& cols) {
  Json a = Json::array();
  for (Eigen::Index m = 0; m < cols.u.cols(); ++m) {
    MotorControls mc;
    if (static_cast<size_t>(m) < cols.names.size()) mc.name = cols.names[static_cast<size_t>(m)];
    mc.u.assign(cols.u.col(m).data(), cols.u.col(m).data() + cols.u.rows());
    if (m < cols.u_post.cols())
      mc.u_post.emplace(cols.u_post.col(m).data(), cols.u_post.col(m).data() + cols.u_post.rows());
    a.push_back(write_fields(mc));
  }
  return a;
}

std::string fnv1a_hex(const std::string& bytes) {
  unsigned long long h = 14695981039346656037ull;  // FNV-1a 64 offset basis
  for (unsigned char c : bytes) {
    h ^= c;
    h *= 1099511628211ull;
  }
  char buf[17];
  std::snprintf(buf, sizeof buf, "%016llx", h);
  return buf;
}

std::string result_to_json(const ResultRecord& r) {
  Json j;
  j["format"] = kFormat;
  j["version"] = kResultFileVersion;
  Json fields = write_fields(r);
  for (auto& item : fields.items()) j[item.key()] = std::move(item.value());
  return j.dump(1) + "\n";
}

Result<ResultRecord> parse_result_json(const std::string& text, const std::string& source) {
  auto parsed = parse_json_text(text, source);
  if (!parsed) return Error::invalid(source + ": " + parsed.error().message);
  Json& j = *parsed;
  // files written without the gait's settings have "settings": {}
  if (j.is_object() && j.contains("gait") && j["gait"].is_object() && j["gait"].contains("settings") &&
      (j["gait"]["settings"].is_null() || j["gait"]["settings"] == Json::object()))
    j["gait"].erase("settings");
  auto r = read_document(j, kFormat, kResultFileVersion, "a Sinew result file", source, ResultRecord{});
  if (!r) return r.error();
  if (r->gait) {
    r->gait->name = r->gait_name;
    if (Status st = validate_gait(*r->gait, "gait.settings"); !st) return Error::invalid(source + ": " + st.error().message);
  }
  return r;
}

Status save_result(const std::string& path, const ResultRecord& r) { return write_file_atomic(path, result_to_json(r)); }

Result<ResultRecord> load_result(const std::string& path) {
  auto text = read_file(path);
  if (!text) return text.error();
  return parse_result_json(*text, path);
}

std::string result_controls_csv(const ResultRecord& r) {
  std::string s = "step,time";
  for (const auto& n : r.motor_names) s += "," + n;
  for (const auto& n : r.motor_names) s += "," + n + "_post";
  s += "\n";
  char buf[64];
  for (int k = 0; k < r.controls.rows(); ++k) {
    std::snprintf(buf, sizeof buf, "%d,%.4f", k + 1, (k + 1) * r.dt);
    s += buf;
    for (int m = 0; m < r.controls.cols(); ++m) {
      std::snprintf(buf, sizeof buf, ",%.9g", r.controls(k, m));
      s += buf;
    }
    for (int m = 0; m < r.controls_post.cols(); ++m) {
      std::snprintf(buf, sizeof buf, ",%.9g", r.controls_post(k, m));
      s += buf;
    }
    s += "\n";
  }
  return s;
}

}  // namespace sinew
