#include "opt/gait.hpp"

#include <cmath>

#include <nlohmann/json.hpp>

namespace sinew {
namespace {

using nlohmann::json;

// reads an optional number at key, checking range; returns an error naming the path
Status read_number(const json& j, const std::string& path, const char* key, double& out, double lo, double hi) {
  if (!j.contains(key)) return ok_status();
  const json& v = j.at(key);
  if (!v.is_number()) return Error::invalid(path + "." + key + ": expected a number");
  const double d = v.get<double>();
  if (!std::isfinite(d) || d < lo || d > hi)
    return Error::invalid(path + "." + key + ": must be in [" + std::to_string(lo) + ", " + std::to_string(hi) +
                          "], got " + std::to_string(d));
  out = d;
  return ok_status();
}

Status read_int(const json& j, const std::string& path, const char* key, int& out, int lo, int hi) {
  double d = out;
  if (auto st = read_number(j, path, key, d, lo, hi); !st) return st;
  if (d != std::floor(d)) return Error::invalid(path + "." + key + ": expected a whole number");
  out = static_cast<int>(d);
  return ok_status();
}

Result<GaitSettings> parse_gait(const std::string& name, const json& j) {
  const std::string path = "gaits." + name;
  if (!j.is_object()) return Error::invalid(path + ": expected an object");
  static const char* known[] = {"prep_steps", "cycle_steps", "keyframes", "symmetric", "control", "target",
                                "incline_deg", "com_weight", "slack_weight", "slack_epsilon", "initial_value",
                                "max_tension", "iterations", "warm_start", "description", "initial_keyframes"};
  for (auto it = j.begin(); it != j.end(); ++it) {
    bool ok = false;
    for (const char* k : known) ok = ok || it.key() == k;
    if (!ok) return Error::invalid(path + "." + it.key() + ": unknown setting");
  }
  GaitSettings g;
  g.name = name;
  Status st = read_int(j, path, "prep_steps", g.timing.prep_steps, 1, 10000);
  if (st) st = read_int(j, path, "cycle_steps", g.timing.cycle_steps, 2, 10000);
  if (st) st = read_int(j, path, "keyframes", g.timing.keyframes, 1, 64);
  if (st) st = read_number(j, path, "incline_deg", g.incline_deg, -60, 60);
  if (st) st = read_number(j, path, "com_weight", g.com_weight, 0, 1e12);
  if (st) st = read_number(j, path, "slack_weight", g.slack_weight, 0, 1e12);
  if (st) st = read_number(j, path, "slack_epsilon", g.slack_epsilon, 0, 1);
  if (st) st = read_number(j, path, "initial_value", g.initial_value, -1, 10);
  if (st) st = read_number(j, path, "max_tension", g.max_tension, 0, 1e4);
  if (st) st = read_int(j, path, "iterations", g.iterations, 0, 10000);
  if (!st) return st.error();
  if (j.contains("symmetric")) {
    if (!j["symmetric"].is_boolean()) return Error::invalid(path + ".symmetric: expected true or false");
    g.symmetric = j["symmetric"].get<bool>();
  }
  if (j.contains("control")) {
    const json& c = j["control"];
    if (c == "contraction") g.mode = ControlMode::kContraction;
    else if (c == "tension") g.mode = ControlMode::kTension;
    else return Error::invalid(path + ".control: expected \"contraction\" or \"tension\"");
  }
  // optional initial guess: {"motor name": [one value per keyframe], ...} [m] (or [N] in
  // tension mode); motors not named start at initial_value. Checked here, read by the
  // optimize command (app/cmd_optimize.cpp), which matches names and the keyframe count.
  if (j.contains("initial_keyframes")) {
    const json& ik = j["initial_keyframes"];
    const std::string ip = path + ".initial_keyframes";
    if (!ik.is_object()) return Error::invalid(ip + ": expected an object {\"motor\": [keyframe values], ...}");
    for (auto it = ik.begin(); it != ik.end(); ++it) {
      const json& v = it.value();
      if (!v.is_array() || v.size() != static_cast<size_t>(g.timing.keyframes))
        return Error::invalid(ip + "." + it.key() + ": expected an array of " + std::to_string(g.timing.keyframes) +
                              " numbers (one per keyframe)");
      std::vector<double> values;
      for (const json& x : v) {
        if (!x.is_number() || !std::isfinite(x.get<double>()))
          return Error::invalid(ip + "." + it.key() + ": expected finite numbers");
        values.push_back(x.get<double>());
      }
      g.initial_keyframes[it.key()] = values;
    }
  }
  if (j.contains("warm_start")) {
    if (!j["warm_start"].is_string()) return Error::invalid(path + ".warm_start: expected a gait name");
    g.warm_start = j["warm_start"].get<std::string>();
  }
  if (j.contains("target")) {
    const json& t = j["target"];
    const std::string tp = path + ".target";
    if (!t.is_object() || !t.contains("type") || !t["type"].is_string())
      return Error::invalid(tp + ": expected an object with \"type\": \"line\", \"arc\" or \"polyline\"");
    const std::string type = t["type"].get<std::string>();
    TargetPath& p = g.target;
    st = read_number(t, tp, "speed", p.speed, 0, 10);
    if (!st) return st.error();
    if (type == "line") {
      p.kind = TargetPath::Kind::kLine;
      st = read_number(t, tp, "heading_deg", p.heading_deg, -360, 360);
    } else if (type == "arc") {
      p.kind = TargetPath::Kind::kArc;
      st = read_number(t, tp, "radius", p.radius, 1e-3, 1e3);
      if (t.contains("turn")) {
        if (t["turn"] == "left") p.turn_left = true;
        else if (t["turn"] == "right") p.turn_left = false;
        else return Error::invalid(tp + ".turn: expected \"left\" or \"right\"");
      }
    } else if (type == "polyline") {
      p.kind = TargetPath::Kind::kPolyline;
      if (!t.contains("points") || !t["points"].is_array() || t["points"].size() < 2)
        return Error::invalid(tp + ".points: expected at least two [x, z] points (metres, from the rest COM)");
      for (size_t i = 0; i < t["points"].size(); ++i) {
        const json& q = t["points"][i];
        if (!q.is_array() || q.size() != 2 || !q[0].is_number() || !q[1].is_number())
          return Error::invalid(tp + ".points[" + std::to_string(i) + "]: expected [x, z]");
        p.polyline.emplace_back(q[0].get<double>(), q[1].get<double>());
        if (!p.polyline.back().allFinite()) return Error::invalid(tp + ".points[" + std::to_string(i) + "]: not finite");
      }
    } else {
      return Error::invalid(tp + ".type: expected \"line\", \"arc\" or \"polyline\", got \"" + type + "\"");
    }
    if (!st) return st.error();
  }
  return g;
}

}  // namespace

Result<std::map<std::string, GaitSettings>> parse_gaits(const std::string& text) {
  json j;
  try {
    j = json::parse(text);
  } catch (const std::exception& e) {
    return Error::invalid(std::string("gaits: not valid JSON: ") + e.what());
  }
  if (!j.is_object()) return Error::invalid("gaits: expected an object of named gaits");
  std::map<std::string, GaitSettings> out;
  for (auto it = j.begin(); it != j.end(); ++it) {
    auto g = parse_gait(it.key(), it.value());
    if (!g) return g.error();
    out[it.key()] = *g;
  }
  for (const auto& [name, g] : out)
    if (!g.warm_start.empty() && !out.count(g.warm_start))
      return Error::invalid("gaits." + name + ".warm_start: no gait named \"" + g.warm_start + "\"");
  return out;
}

std::string gait_to_json(const GaitSettings& g) {
  json j;
  j["prep_steps"] = g.timing.prep_steps;
  j["cycle_steps"] = g.timing.cycle_steps;
  j["keyframes"] = g.timing.keyframes;
  j["symmetric"] = g.symmetric;
  j["control"] = g.mode == ControlMode::kContraction ? "contraction" : "tension";
  json t;
  t["speed"] = g.target.speed;
  switch (g.target.kind) {
    case TargetPath::Kind::kLine:
      t["type"] = "line";
      t["heading_deg"] = g.target.heading_deg;
      break;
    case TargetPath::Kind::kArc:
      t["type"] = "arc";
      t["radius"] = g.target.radius;
      t["turn"] = g.target.turn_left ? "left" : "right";
      break;
    case TargetPath::Kind::kPolyline:
      t["type"] = "polyline";
      t["points"] = json::array();
      for (const auto& p : g.target.polyline) t["points"].push_back({p.x(), p.y()});
      break;
  }
  j["target"] = t;
  j["incline_deg"] = g.incline_deg;
  j["com_weight"] = g.com_weight;
  j["slack_weight"] = g.slack_weight;
  j["slack_epsilon"] = g.slack_epsilon;
  j["initial_value"] = g.initial_value;
  if (!g.initial_keyframes.empty()) j["initial_keyframes"] = g.initial_keyframes;
  j["max_tension"] = g.max_tension;
  j["iterations"] = g.iterations;
  if (!g.warm_start.empty()) j["warm_start"] = g.warm_start;
  return j.dump();
}

Result<Eigen::VectorXd> initial_parameters(const Model& model, const ControlParameterization& param,
                                           const GaitSettings& gait) {
  Eigen::MatrixXd kf = Eigen::MatrixXd::Constant(model.num_motors(), gait.timing.keyframes, gait.initial_value);
  for (const auto& [name, values] : gait.initial_keyframes) {
    int m = -1;
    for (int i = 0; i < model.num_motors(); ++i)
      if (model.motors[i].name == name) m = i;
    if (m < 0) return Error::invalid("gaits." + gait.name + ".initial_keyframes: no motor named '" + name + "'");
    if (static_cast<int>(values.size()) != gait.timing.keyframes)
      return Error::invalid("gaits." + gait.name + ".initial_keyframes." + name + ": expected " +
                            std::to_string(gait.timing.keyframes) + " values");
    for (int j = 0; j < gait.timing.keyframes; ++j) kf(m, j) = values[j];
  }
  return Eigen::VectorXd(param.parameters_from_keyframes(kf).cwiseMax(param.lower_bounds()).cwiseMin(param.upper_bounds()));
}

std::vector<Eigen::Vector3d> target_com(const TargetPath& path, const Eigen::Vector3d& rest, const GaitTiming& timing,
                                        double h) {
  const int K = timing.total_steps();
  std::vector<Eigen::Vector3d> out(K, rest);
  for (int k = timing.prep_steps + 1; k <= K; ++k) {
    const double s = path.speed * (k - timing.prep_steps) * h;  // arc length walked [m]
    Eigen::Vector2d d(0, 0);                                     // (x, z) offset
    switch (path.kind) {
      case TargetPath::Kind::kLine: {
        const double a = path.heading_deg * M_PI / 180;
        d = s * Eigen::Vector2d(std::cos(a), std::sin(a));
        break;
      }
      case TargetPath::Kind::kArc: {
        const double th = s / path.radius, side = path.turn_left ? 1.0 : -1.0;
        d = Eigen::Vector2d(path.radius * std::sin(th), side * path.radius * (1 - std::cos(th)));
        break;
      }
      case TargetPath::Kind::kPolyline: {
        double left = s;
        d = path.polyline.back();
        for (size_t i = 0; i + 1 < path.polyline.size(); ++i) {
          const Eigen::Vector2d seg = path.polyline[i + 1] - path.polyline[i];
          const double len = seg.norm();
          if (left <= len && len > 0) {
            d = path.polyline[i] + seg * (left / len);
            break;
          }
          left -= len;
        }
        break;
      }
    }
    out[k - 1] = rest + Eigen::Vector3d(d.x(), 0, d.y());
  }
  return out;
}

}  // namespace sinew
