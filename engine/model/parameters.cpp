// The parameter table: one row per model parameter (model/parameters.hpp).
#include "model/parameters.hpp"

#include <algorithm>
#include <sstream>

#include "common/json_archive.hpp"
#include "model/compile.hpp"
#include "model/model.hpp"

namespace sinew {

namespace {

using K = ModelParameter;

double& friction_of(RobotSpec& s) {
  return s.ground.friction_model == FrictionModel::kCoulomb ? s.ground.coulomb_friction : s.ground.friction;
}
double mean_cable_stiffness(const RobotSpec& s) {
  double mean = 0;
  for (const auto& c : s.cables) mean += c.stiffness / static_cast<double>(s.cables.size());
  return mean;
}
double mean_cable_stiffness(const Model& m) {
  double mean = 0;
  for (const auto& c : m.cables) mean += c.spring.stiffness / static_cast<double>(m.cables.size());
  return mean;
}
void set_lame(Model& m) {
  m.mu = lame_mu(m.youngs_modulus, m.poisson_ratio);
  m.lambda = lame_lambda(m.youngs_modulus, m.poisson_ratio);
}

const ParameterRow kRows[] = {
    {K::kYoungsModulus, "youngs_modulus", "Young's modulus", "material.youngs_modulus", nullptr, {1e2, 1e10}, {},
     [](const RobotSpec& s) { return s.material.youngs_modulus; },
     [](RobotSpec& s, double v) { s.material.youngs_modulus = v; },
     [](const Model& m) { return m.youngs_modulus; },
     [](Model& m, double v) { m.youngs_modulus = v; set_lame(m); }},
    {K::kPoissonRatio, "poisson_ratio", "Poisson's ratio", "material.poisson_ratio", nullptr, {0.01, 0.49}, {},
     [](const RobotSpec& s) { return s.material.poisson_ratio; },
     [](RobotSpec& s, double v) { s.material.poisson_ratio = v; },
     [](const Model& m) { return m.poisson_ratio; },
     [](Model& m, double v) { m.poisson_ratio = v; set_lame(m); }},
    {K::kDensity, "density", "density", "material.density", nullptr, {1.0, 2e4}, {},
     [](const RobotSpec& s) { return s.material.density; },
     [](RobotSpec& s, double v) { s.material.density = v; },
     [](const Model& m) { return m.density; },
     [](Model& m, double v) {
       m.node_mass += (v - m.density) * m.node_volume;
       m.body_mass = v * m.node_volume.sum();
       m.density = v;
     }},
    {K::kMotorMass, "motor_mass", "motor mass", "motor_mass.mass", nullptr, {1e-5, 1e2}, {},
     [](const RobotSpec& s) { return s.motor_mass.mass; },
     [](RobotSpec& s, double v) { s.motor_mass.mass = v; },
     [](const Model& m) { return m.motor_mass; },
     [](Model& m, double v) {
       for (int n : m.motor_nodes) m.node_mass[n] += (v - m.motor_mass) / static_cast<double>(m.motor_nodes.size());
       if (!m.motor_nodes.empty()) m.motor_mass = v;
     }},
    {K::kFriction, "friction", "friction", "ground.friction", "ground.coulomb_friction", {1e-3, 1e5},
     ParameterBounds{1e-3, 5.0},
     [](const RobotSpec& s) { return s.ground.friction_model == FrictionModel::kCoulomb ? s.ground.coulomb_friction : s.ground.friction; },
     [](RobotSpec& s, double v) { friction_of(s) = v; },
     [](const Model& m) { return m.coulomb ? m.coulomb_friction : m.friction; },
     [](Model& m, double v) { (m.coulomb ? m.coulomb_friction : m.friction) = v; }},
    {K::kDamping, "damping", "damping", "material.damping", nullptr, {1e-4, 1e6}, {},
     [](const RobotSpec& s) { return s.material.damping; },
     [](RobotSpec& s, double v) { s.material.damping = v; },
     [](const Model& m) { return m.damping; },
     [](Model& m, double v) { m.damping = v; }},
    {K::kContactStiffness, "contact_stiffness", "contact stiffness", "ground.stiffness", nullptr, {1.0, 1e7}, {},
     [](const RobotSpec& s) { return s.ground.stiffness; },
     [](RobotSpec& s, double v) { s.ground.stiffness = v; },
     [](const Model& m) { return m.contact.stiffness; },
     [](Model& m, double v) { m.contact.stiffness = v; }},
    {K::kCableStiffness, "cable_stiffness", "cable stiffness", "cables[*].stiffness", nullptr, {1.0, 1e7}, {},
     [](const RobotSpec& s) { return mean_cable_stiffness(s); },
     [](RobotSpec& s, double v) {
       const double mean = mean_cable_stiffness(s);
       for (auto& c : s.cables) c.stiffness = mean > 0 ? c.stiffness * v / mean : v;
     },
     [](const Model& m) { return mean_cable_stiffness(m); },
     [](Model& m, double v) {
       const double mean = mean_cable_stiffness(m);
       for (auto& c : m.cables) c.spring.stiffness = mean > 0 ? c.spring.stiffness * v / mean : v;
     }},
};

bool coulomb(const RobotSpec& s) { return s.ground.friction_model == FrictionModel::kCoulomb; }

}  // namespace

std::span<const ParameterRow> parameter_table() { return kRows; }

const ParameterRow& parameter_row(ModelParameter p) {
  for (const ParameterRow& r : kRows)
    if (r.id == p) return r;
  return kRows[0];  // unreachable: every id has a row (tested)
}

std::vector<ModelParameter> all_parameters() {
  std::vector<ModelParameter> out;
  for (const ParameterRow& r : kRows) out.push_back(r.id);
  return out;
}

const char* parameter_name(ModelParameter p) { return parameter_row(p).name; }
const char* parameter_title(ModelParameter p) { return parameter_row(p).title; }

std::optional<ModelParameter> parameter_from_name(const std::string& name) {
  for (const ParameterRow& r : kRows)
    if (name == r.name || name == r.path || (r.coulomb_path && name == r.coulomb_path)) return r.id;
  return std::nullopt;
}

Result<std::vector<ModelParameter>> parse_parameter_list(const std::string& list) {
  std::vector<ModelParameter> out;
  std::stringstream ss(list);
  std::string item;
  while (std::getline(ss, item, ',')) {
    item.erase(0, item.find_first_not_of(" \t"));
    item.erase(item.find_last_not_of(" \t") + 1);
    if (item.empty()) continue;
    auto p = parameter_from_name(item);
    if (!p) {
      std::string known;
      for (const ParameterRow& r : kRows)
        known += (known.empty() ? "" : ", ") + std::string(r.name) + " (" + r.path +
                 (r.coulomb_path ? std::string(" or ") + r.coulomb_path : std::string()) + ")";
      return Error::invalid("--fit: unknown parameter \"" + item + "\"; the fittable ones are " + known);
    }
    if (std::find(out.begin(), out.end(), *p) != out.end())
      return Error::invalid("--fit: \"" + item + "\" is listed twice");
    out.push_back(*p);
  }
  if (out.empty()) return Error::invalid("--fit: name at least one parameter (for example youngs_modulus,friction)");
  return out;
}

std::string parameter_field(const RobotSpec& spec, ModelParameter p) {
  const ParameterRow& r = parameter_row(p);
  return r.coulomb_path && coulomb(spec) ? r.coulomb_path : r.path;
}

std::optional<Field> robot_field(const std::string& path) {
  // a spec with one of everything, so that every field has a path ("cables[0]" for "cables[*]")
  RobotSpec probe;
  probe.cables.resize(1);
  probe.motors.resize(1);
  probe.markers.resize(1);
  std::string wanted;
  for (size_t i = 0; i < path.size(); ++i) {
    const bool every = path.compare(i, 3, "[*]") == 0;
    wanted += every ? "[0]" : std::string(1, path[i]);
    if (every) i += 2;
  }
  std::optional<Field> found;
  for_each_leaf(probe, "", [&](const std::string& p, const Field& f, const auto&) {
    if (p == wanted) found = f;
  });
  return found;
}

const char* parameter_unit(const RobotSpec& spec, ModelParameter p) {
  const std::optional<Field> f = robot_field(parameter_field(spec, p));
  return f ? f->unit : "";
}

ParameterBounds parameter_bounds(const RobotSpec& spec, ModelParameter p) {
  const ParameterRow& r = parameter_row(p);
  return r.coulomb_bounds && coulomb(spec) ? *r.coulomb_bounds : r.bounds;
}

double parameter_value(const RobotSpec& spec, ModelParameter p) { return parameter_row(p).get(spec); }

RobotSpec with_parameter(const RobotSpec& spec, ModelParameter p, double value) {
  RobotSpec s = spec;
  parameter_row(p).set(s, value);
  return s;
}

double model_parameter(const Model& model, ModelParameter p) { return parameter_row(p).get_model(model); }
void set_model_parameter(Model& model, ModelParameter p, double value) { parameter_row(p).set_model(model, value); }

}  // namespace sinew
