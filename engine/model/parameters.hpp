#pragma once
// The model parameters, one row each: what calibration fits, what the derivative
// checker tests and (next) the design parameters co-design moves. A row says where the
// parameter lives in the robot file (its field path: the unit, label and range come
// from that field's declaration in spec/robot_spec.hpp), the bounds a fit keeps it in,
// how it is read from and set in a spec and a compiled model; each energy term gives its
// derivative with respect to the row's id (EnergyTerm::add_gradient_parameter_derivative).
// A new parameter is its id, one row, and its energy terms' derivatives.
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "common/field.hpp"
#include "common/result.hpp"
#include "spec/robot_spec.hpp"

namespace sinew {

struct Model;

// a row's id; the energy terms switch on it for their parameter derivatives
enum class ModelParameter {
  kYoungsModulus,
  kPoissonRatio,
  kDensity,
  kMotorMass,
  kFriction,          // the friction law's coefficient: ground.friction (paper) or ground.coulomb_friction
  kDamping,
  kContactStiffness,
  kCableStiffness,    // every cable's stiffness, scaled together: the value is their mean
};

struct ParameterBounds {
  double lo = 0, hi = 0;
};

struct ParameterRow {
  ModelParameter id;
  const char* name;   // the short name (command line alias, CAL.json): "youngs_modulus"
  const char* title;  // for people: "Young's modulus"
  // its robot-file field; `coulomb_path` where the Coulomb friction law stores it elsewhere
  const char* path;
  const char* coulomb_path;
  // the range a fit keeps it in (a prior on real foams and contacts, inside the field's range),
  // and under the Coulomb law where that differs
  ParameterBounds bounds;
  std::optional<ParameterBounds> coulomb_bounds;
  double (*get)(const RobotSpec&);
  void (*set)(RobotSpec&, double);
  double (*get_model)(const Model&);
  // sets it in a compiled model exactly as compile_model would have from the spec
  void (*set_model)(Model&, double);
};

// every row, in the order of the ids
std::span<const ParameterRow> parameter_table();
const ParameterRow& parameter_row(ModelParameter p);
std::vector<ModelParameter> all_parameters();

// the short name ("youngs_modulus"), and the title for people ("Young's modulus")
const char* parameter_name(ModelParameter p);
const char* parameter_title(ModelParameter p);
// by short name or by field path ("material.youngs_modulus", "ground.coulomb_friction")
std::optional<ModelParameter> parameter_from_name(const std::string& name);
// "youngs_modulus,material.density" -> parameters (the error names the unknown one and lists the known)
Result<std::vector<ModelParameter>> parse_parameter_list(const std::string& list);

// the robot-file field it is under the spec's friction law, its declaration, its unit
std::string parameter_field(const RobotSpec& spec, ModelParameter p);
// the declaration of the field `path` names ("cables[*].stiffness": of every cable's)
std::optional<Field> robot_field(const std::string& path);
const char* parameter_unit(const RobotSpec& spec, ModelParameter p);
ParameterBounds parameter_bounds(const RobotSpec& spec, ModelParameter p);

double parameter_value(const RobotSpec& spec, ModelParameter p);
RobotSpec with_parameter(const RobotSpec& spec, ModelParameter p, double value);
double model_parameter(const Model& model, ModelParameter p);
void set_model_parameter(Model& model, ModelParameter p, double value);

}  // namespace sinew
