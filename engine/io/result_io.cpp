#include "io/result_io.hpp"

#include <cmath>
#include <cstdio>

#include <nlohmann/json.hpp>

#include "common/atomic_file.hpp"
#include "io/controls_io.hpp"
#include "spec/gait_json.hpp"

namespace sinew {
namespace {

using nlohmann::json;

json vec3s(const std::vector<Eigen::Vector3d>& v) {
  json a = json::array();
  for (const auto& p : v) a.push_back({p.x(), p.y(), p.z()});
  return a;
}

// every field of an iteration report, with its key in the file (written and read the same way)
template <class Visitor, class Report>
void visit_iteration_fields(Visitor&& v, Report& it) {
  v("iteration", it.iteration);
  v("objective", it.objective);
  v("com", it.com);
  v("slack", it.slack);
  v("step", it.step_norm);
  v("gradient", it.gradient_norm);
  v("line_search_trials", it.line_search_trials);
  v("failed_rollouts", it.failed_rollouts);
  v("accepted", it.accepted);
  v("quasi_newton", it.quasi_newton);
  v("seconds", it.seconds);
  v("sensitivity_seconds", it.sensitivity_seconds);
  v("rollout_seconds", it.rollout_seconds);
  v("stage", it.stage);
  v("stages", it.stages);
  v("stage_turn_deg", it.stage_turn_deg);
}

// every field of a continuation stage, and of the continuation's report, with its key in
// the file (written and read the same way)
template <class Visitor, class Stage>
void visit_stage_fields(Visitor&& v, Stage& s) {
  v("target_turn_deg", s.target_turn_deg);
  v("iterations", s.iterations);
  v("objective", s.objective);
  v("heading_change_deg", s.heading_change_deg);
  v("seconds", s.seconds);
}
template <class Visitor, class Report>
void visit_continuation_fields(Visitor&& v, Report& c) {
  v("direct_objective", c.direct_objective);
  v("direct_heading_change_deg", c.direct_heading_change_deg);
  v("direct_seconds", c.direct_seconds);
  v("kept", c.kept);
  v("failure", c.failure);
}

// the gait's figures beyond speed and heading, under "report" (written and read the same way)
template <class Visitor, class Record>
void visit_report_fields(Visitor&& v, Record& r) {
  v("speed_cycles_1_2_body_lengths_per_min", r.speed_cycles_1_2);
  v("speed_cycles_3_4_body_lengths_per_min", r.speed_cycles_3_4);
  v("target_heading_change_deg", r.target_heading_change_deg);
  v("heading_error_deg", r.heading_error_deg);
  v("max_tilt_deg", r.max_tilt_deg);
  v("settle_speed_m_per_s", r.settle_speed);
  v("settle_note", r.settle_note);
  v("discovery_seconds", r.discovery_seconds);
  v("discovery_evaluations", r.discovery_evaluations);
  v("discovery_origin", r.discovery_origin);
  v("verdict", r.verdict);
}

json column(const Eigen::MatrixXd& M, int c) {
  json a = json::array();
  for (int k = 0; k < M.rows(); ++k) a.push_back(M(k, c));
  return a;
}

}  // namespace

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
  json j;
  j["format"] = "sinew-result";
  j["version"] = kResultFileVersion;
  j["robot"] = {{"path", r.robot_path}, {"name", r.robot_name}, {"hash_fnv1a64", r.robot_hash},
                {"body_length", r.body_length}};
  // the gait as the robot file writes it
  j["gait"] = {{"name", r.gait_name}, {"settings", r.gait ? json(gait_to_json(*r.gait)) : json::object()}};
  json its = json::array();
  for (const auto& it : r.iterations) {
    json o;
    visit_iteration_fields(
        [&](const char* key, const auto& v) { o[key] = v; }, it);
    its.push_back(std::move(o));
  }
  j["iterations"] = its;
  j["stop_reason"] = r.stop_reason;
  j["objective"] = r.objective;
  j["timing"] = {{"rollout", r.rollout_seconds}, {"sensitivity_pass", r.sensitivity_seconds},
                 {"iteration", r.iteration_seconds}, {"total", r.total_seconds}};
  j["com"] = vec3s(r.com);
  j["target_com"] = vec3s(r.target);
  j["speed_body_lengths_per_min"] = r.speed_body_lengths_per_min;
  j["heading_change_deg"] = r.heading_change_deg;
  j["objective_terms"] = r.objective_terms;
  j["report"] = json::object();
  visit_report_fields([&](const char* key, const auto& v) { j["report"][key] = v; }, r);
  if (r.continuation) {
    json c;
    visit_continuation_fields([&](const char* key, const auto& v) { c[key] = v; }, *r.continuation);
    c["stages"] = json::array();
    for (const auto& st : r.continuation->stages) {
      json o;
      visit_stage_fields([&](const char* key, const auto& v) { o[key] = v; }, st);
      c["stages"].push_back(std::move(o));
    }
    j["report"]["continuation"] = c;
  }
  j["parameters"] = {{"symmetric", r.symmetric}, {"z", std::vector<double>(r.z.data(), r.z.data() + r.z.size())}};
  json kf = json::array();
  for (int m = 0; m < r.keyframes.rows(); ++m) {
    json row = json::array();
    for (int c = 0; c < r.keyframes.cols(); ++c) row.push_back(r.keyframes(m, c));
    kf.push_back(row);
  }
  j["parameters"]["keyframes"] = kf;
  json motors = json::array();
  for (size_t m = 0; m < r.motor_names.size(); ++m)
    motors.push_back({{"name", r.motor_names[m]}, {"u", column(r.controls, static_cast<int>(m))},
                      {"u_post", column(r.controls_post, static_cast<int>(m))}});
  j["controls"] = {{"dt", r.dt}, {"mode", r.mode == ControlMode::kContraction ? "contraction" : "tension"},
                   {"motors", motors}};
  return j.dump(1) + "\n";
}

Result<ResultRecord> parse_result_json(const std::string& text, const std::string& source) {
  json j;
  try {
    j = json::parse(text);
  } catch (const std::exception& e) {
    return Error::invalid(source + ": not valid JSON (" + e.what() + ")");
  }
  try {
    if (j.value("format", "") != "sinew-result")
      return Error::invalid(source + ": not a Sinew result file (\"format\" is not \"sinew-result\")");
    if (j.value("version", 0) > kResultFileVersion)
      return Error::invalid(source + ": written by a newer Sinew (version " + std::to_string(j.value("version", 0)) + ")");
    ResultRecord r;
    r.robot_path = j["robot"].value("path", "");
    r.robot_name = j["robot"].value("name", "");
    r.robot_hash = j["robot"].value("hash_fnv1a64", "");
    r.body_length = j["robot"].value("body_length", 0.0);
    r.gait_name = j["gait"].value("name", "");
    // the settings, read by the robot file's gait reader; none (or {}) in files written without them
    if (const json& settings = j["gait"]["settings"]; !settings.is_null() && !settings.empty()) {
      auto gait = gait_from_json(nlohmann::ordered_json(settings), r.gait_name, "gait.settings");
      if (!gait) return Error::invalid(source + ": " + gait.error().message);
      r.gait = std::move(*gait);
    }
    r.stop_reason = j.value("stop_reason", "");
    r.objective = j.value("objective", 0.0);
    r.speed_body_lengths_per_min = j.value("speed_body_lengths_per_min", 0.0);
    r.heading_change_deg = j.value("heading_change_deg", 0.0);
    if (j.contains("objective_terms") && j["objective_terms"].is_object())
      for (auto it = j["objective_terms"].begin(); it != j["objective_terms"].end(); ++it)
        if (it->is_number()) r.objective_terms[it.key()] = it->get<double>();
    const bool has_report = j.contains("report") && j["report"].is_object();
    if (has_report) visit_report_fields([&](const char* key, auto& v) { v = j["report"].value(key, v); }, r);
    if (has_report && j["report"].contains("continuation")) {
      const json& c = j["report"]["continuation"];
      if (!c.is_object() || (c.contains("stages") && !c["stages"].is_array()))
        return Error::invalid(source + ": report.continuation: expected an object with a \"stages\" array");
      ContinuationReport rep;
      visit_continuation_fields([&](const char* key, auto& v) { v = c.value(key, v); }, rep);
      if (c.contains("stages"))
        for (const json& o : c["stages"]) {
          if (!o.is_object()) return Error::invalid(source + ": report.continuation.stages: expected an array of objects");
          ContinuationStage st;
          visit_stage_fields([&](const char* key, auto& v) { v = o.value(key, v); }, st);
          rep.stages.push_back(st);
        }
      r.continuation = std::move(rep);
    }
    r.symmetric = j["parameters"].value("symmetric", false);
    const auto z = j["parameters"]["z"].get<std::vector<double>>();
    r.z = Eigen::Map<const Eigen::VectorXd>(z.data(), static_cast<Eigen::Index>(z.size()));
    const json& kf = j["parameters"]["keyframes"];
    if (kf.size() > 0) {
      if (!kf.is_array() || !kf[0].is_array())
        return Error::invalid(source + ": parameters.keyframes: expected an array of arrays (one per motor)");
      r.keyframes.resize(static_cast<Eigen::Index>(kf.size()), static_cast<Eigen::Index>(kf[0].size()));
      for (size_t m = 0; m < kf.size(); ++m) {
        if (!kf[m].is_array() || kf[m].size() != kf[0].size())
          return Error::invalid(source + ": parameters.keyframes[" + std::to_string(m) +
                                "]: every motor needs the same number of keyframes (" + std::to_string(kf[0].size()) +
                                ")");
        for (size_t c = 0; c < kf[m].size(); ++c) r.keyframes(m, c) = kf[m][c].get<double>();
      }
    }
    // the controls block, read by the controls reader (io/controls_io.hpp), once its time step is one
    r.dt = j["controls"].at("dt").get<double>();
    if (!(std::isfinite(r.dt) && r.dt > 0 && r.dt <= 1))
      return Error::invalid(source + ": controls.dt: must be a time step in (0, 1] seconds, got " + std::to_string(r.dt));
    auto controls = parse_controls_json(text, source);
    if (!controls) {
      std::string why = controls.error().message;
      if (why.rfind(source + ": ", 0) == 0) why.erase(0, source.size() + 2);
      return Error::invalid(source + ": malformed result file (" + why + ")");
    }
    r.mode = controls->mode;
    r.motor_names = controls->motors;
    const int M = static_cast<int>(controls->motors.size());
    const int K = M ? static_cast<int>(controls->values[0].size()) : 0;
    r.controls.resize(K, M);
    r.controls_post.resize(K, M);
    for (int m = 0; m < M; ++m) {
      const std::vector<double>& u = controls->values[m];
      const std::vector<double>& up = controls->values_post[m].empty() ? u : controls->values_post[m];
      if (static_cast<int>(u.size()) != K)
        return Error::invalid(source + ": controls.motors[" + std::to_string(m) + "]: every motor needs the same number of steps");
      for (int k = 0; k < K; ++k) {
        r.controls(k, m) = u[k];
        r.controls_post(k, m) = up[k];
      }
    }
    auto read_points = [&](const char* key, std::vector<Eigen::Vector3d>& out) {
      for (const auto& p : j.value(key, json::array())) out.emplace_back(p.at(0).get<double>(), p.at(1).get<double>(), p.at(2).get<double>());
    };
    read_points("com", r.com);
    read_points("target_com", r.target);
    // a result's numbers feed plots, warm starts and motors: none may be huge or missing
    for (const auto* pts : {&r.com, &r.target})
      for (size_t k = 0; k < pts->size(); ++k)
        if (!((*pts)[k].allFinite() && (*pts)[k].cwiseAbs().maxCoeff() <= 1e6))
          return Error::invalid(source + ": " + (pts == &r.com ? "com" : "target_com") + "[" + std::to_string(k) +
                                "]: position out of range (beyond 1e6 m)");
    if (!r.z.allFinite() || !r.keyframes.allFinite())
      return Error::invalid(source + ": parameters: non-finite keyframe values");
    for (const auto& it : j.value("iterations", json::array())) {
      IterationReport ir;
      visit_iteration_fields([&](const char* key, auto& v) { v = it.value(key, v); }, ir);
      r.iterations.push_back(ir);
    }
    return r;
  } catch (const std::exception& e) {
    return Error::invalid(source + ": malformed result file (" + e.what() + ")");
  }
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
