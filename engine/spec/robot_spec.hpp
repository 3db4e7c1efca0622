#pragma once
// RobotSpec: the editable, serializable description of a robot (the project
// file, robots/*.json). The editor and the command line edit a spec; the
// engine compiles it into an immutable Model (model/compile.hpp).
// All quantities are SI: metres, kilograms, seconds, pascals, newtons.
#include <array>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "common/result.hpp"
#include "mesh/mesh.hpp"
#include "mesh/mesh_io.hpp"
#include "spec/gait_spec.hpp"

namespace sinew {

inline constexpr int kRobotFileVersion = 1;

// where the body's tet mesh comes from
struct BodySpec {
  // either a stored tet mesh (Medit .mesh, path relative to the robot file) ...
  std::string tet_mesh_path;
  // ... or a surface mesh to tetrahedralize at compile time
  std::string surface_mesh_path;
  ImportOptions import_options;
  TetrahedralizeOptions tet_options;
};

struct MaterialSpec {
  double youngs_modulus = 3.0e4;   // [Pa]
  double poisson_ratio = 0.35;     // [-], in (-1, 0.5)
  double density = 48.0;           // [kg/m^3]
  // Kelvin-Voigt viscosity eta [Pa s] of the foam (energy/damping.hpp): stress eta * 2 sym(dF/dt)
  // on top of the elastic one; 0 (the default, the paper's model) turns it off
  double damping = 0.0;
};

// a tracked point on the body (motion capture): bound to the closest surface point
// of the rest shape when the model compiles, and carried with the body
struct MarkerSpec {
  std::string name;
  std::array<double, 3> position{0, 0, 0};  // rest frame [m]: x forward, y up
  bool operator==(const MarkerSpec&) const = default;
};

// the motor assembly sits on top of the body and is modelled as extra mass on nodes
struct MotorMassSpec {
  double mass = 0.0;               // [kg], spread evenly over the carrying nodes
  std::vector<int> nodes;          // explicit node indices; if empty, `top_band` selects them
  double top_band = 0.005;         // [m]: every node within this distance of the highest node
};

// one point of a cable polyline, bound to a boundary triangle of the tet mesh
struct CablePoint {
  int triangle = 0;                          // index into boundary_triangles(tet mesh)
  std::array<double, 3> barycentric{1.0 / 3, 1.0 / 3, 1.0 / 3};  // sums to 1, each >= 0
};

struct CableSpec {
  std::string name;
  std::vector<CablePoint> points;  // at least 2
  double stiffness = 2000.0;       // [N/m] of the one-sided spring
  std::optional<double> assembly_length;  // alpha0 [m]; default: the rest-shape length
};

// how a motor is wired to its RoboClaw controller; the defaults are the paper's
// hardware: Pololu 298:1 micro metal gearmotors with 12 CPR motor encoders on
// RoboClaw 2x7A controllers, two motors per controller
struct MotorHardwareSpec {
  std::optional<int> address;           // packet-serial address 0x80..0x87; unset: 0x80 + motor index / 2
  std::optional<int> channel;           // 1 (M1) or 2 (M2); unset: 1 + motor index % 2
  double counts_per_revolution = 3576;  // encoder counts per output-shaft revolution (12 CPR x 298)
  int direction = 1;                    // +1 or -1: the sign of the counts that wind cable in (u grows)
  double max_speed_rpm = 150;           // [rev/min] of the output shaft; set-points needing more are refused
                                        // (the 298:1 runs 100-110 rpm free, so above that it lags)
  bool operator==(const MotorHardwareSpec&) const = default;
};

struct MotorSpec {
  std::string name;
  std::vector<int> cables;         // one cable, or a tendon pair driven together
  double spool_radius = 0.005;     // [m]; u = r * theta
  double min_contraction = -0.01;  // [m] bounds on the contracted length u
  double max_contraction = 0.03;   // [m]
  int mirror = -1;                 // index of the mirror-partner motor for bilateral symmetry, -1 for none
  MotorHardwareSpec hardware;      // controller wiring and encoder, for playing results on the robot
};

// the serial line to the motor controllers (robot file "serial"; optional)
struct SerialSpec {
  std::string port = "/dev/ttyACM0";  // default device; the command line's --port overrides it
  int baud = 115200;                  // packet-serial baud rate (USB ports ignore it)
  double timeout = 0.3;               // [s] controller serial timeout (command 14): motors stop when the
                                      // host is silent this long; 0 disables it, at most 25.5
  bool operator==(const SerialSpec&) const = default;
};

// the ground's friction law (energy/contact.hpp)
enum class FrictionModel {
  kPaper,    // viscous: mu N_prev |dx_t|^2 (the paper's; nothing ever sticks)
  kCoulomb,  // smoothed Coulomb with a lagged normal force (as in incremental potential contact): sticks below mu_c N
};

struct GroundSpec {
  bool enabled = true;
  FrictionModel friction_model = FrictionModel::kPaper;
  double friction = 50.0;          // mu [1/m]: tangential energy mu * N_prev * |dx_t|^2 (the paper's law)
  double coulomb_friction = 0.6;   // mu_c, dimensionless (the Coulomb law): |friction force| <= mu_c N
  // [m/s] below which the Coulomb force is smoothed to zero at rest (IPC's eps_v): a body held
  // by friction creeps at most about half of it; smaller holds tighter and costs Newton
  // iterations (the Puppy's walk at 1e-5 needs ~200 per step, at 1e-4 it simulates in 3x its
  // viscous time)
  double coulomb_slip_speed = 1e-4;
  double stiffness = 2000.0;       // [N/m] of the one-sided normal penalty per node
  double incline_deg = 0.0;        // ground tilt, realized by rotating gravity about +z
};

struct SimulationSpec {
  double time_step = 0.033;        // h [s]
  int steps = 168;                 // default rollout length
  double gravity = 9.81;           // [m/s^2]
  int max_newton_iterations = 30;  // factorizations per step while Newton struggles (to 4x while each still lowers the energy)
  double newton_tolerance = 1e-6;  // residual force per node relative to the robot's weight
};

struct RobotSpec {
  int version = kRobotFileVersion;
  std::string name;
  std::string description;
  BodySpec body;
  MaterialSpec material;
  MotorMassSpec motor_mass;
  std::vector<CableSpec> cables;
  std::vector<MotorSpec> motors;
  std::vector<MarkerSpec> markers;  // motion-capture markers (calibration); optional
  GroundSpec ground;
  SimulationSpec simulation;
  SerialSpec serial;
  // the gaits the optimizer can run, by name (each GaitSpec::name is its key)
  std::map<std::string, GaitSpec> gaits;
  // directory that relative paths resolve against; set by load_robot, never saved
  std::string base_dir;
};

// a motor's controller address and channel, defaults resolved (motor i: 0x80 + i / 2, channel 1 + i % 2)
inline int motor_address(const RobotSpec& spec, size_t i) {
  return spec.motors[i].hardware.address.value_or(0x80 + static_cast<int>(i / 2));
}
inline int motor_channel(const RobotSpec& spec, size_t i) {
  return spec.motors[i].hardware.channel.value_or(1 + static_cast<int>(i % 2));
}

// JSON <-> spec. Paths inside the spec are kept as written; `base_dir` resolves them.
Result<RobotSpec> parse_robot_json(const std::string& json_text);
// the same without validate_robot: for autosaves of work in progress (a cable with one
// point so far); every value is still type- and range-checked as it is read
Result<RobotSpec> parse_robot_json_draft(const std::string& json_text);
std::string robot_to_json(const RobotSpec& spec);
Result<RobotSpec> load_robot(const std::string& path);                  // read + parse + validate
Status save_robot(const std::string& path, const RobotSpec& spec);      // atomic

// where the body's tet mesh comes from: the files the spec names, or the caller (a mesh
// made in the editor and not yet saved, handed to compile_model with the spec)
enum class BodySource { kFiles, kGiven };
// checks ranges and cross references that do not need the mesh (names the field on error);
// with BodySource::kGiven the spec need not name a mesh file
Status validate_robot(const RobotSpec& spec, BodySource body = BodySource::kFiles);
// the gait part of validate_robot: each gait's ranges, names and warm_start references
Status validate_gaits(const std::map<std::string, GaitSpec>& gaits);
// one gait's ranges; `path` names it in messages ("gaits.walk")
Status validate_gait(const GaitSpec& gait, const std::string& path);

}  // namespace sinew
