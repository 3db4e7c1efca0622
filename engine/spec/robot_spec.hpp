#pragma once
// RobotSpec: the editable, serializable description of a robot (the project
// file, robots/*.json). The editor and the command line edit a spec; the
// engine compiles it into an immutable Model (model/compile.hpp).
// All quantities are SI: metres, kilograms, seconds, pascals, newtons.
#include <array>
#include <map>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "common/field.hpp"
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
  bool operator==(const BodySpec&) const = default;
};

struct MaterialSpec {
  double youngs_modulus = 3.0e4;   // [Pa]
  double poisson_ratio = 0.35;     // [-], in (-1, 0.5)
  double density = 48.0;           // [kg/m^3]
  // Kelvin-Voigt viscosity eta [Pa s] of the foam (energy/damping.hpp): stress eta * 2 sym(dF/dt)
  // on top of the elastic one; 0 (the default, the paper's model) turns it off
  double damping = 0.0;
  bool operator==(const MaterialSpec&) const = default;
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
  bool operator==(const MotorMassSpec&) const = default;
};

// one point of a cable polyline, bound to the body's surface. Given either by a position
// in the rest frame (bound when the model compiles to the closest surface point, like a
// marker, so it survives re-meshing) or by a boundary triangle and barycentric weights.
struct CablePoint {
  // rest frame [m]; when set, triangle and barycentric are not stored: they hold where the
  // position last bound (the editor draws from them; compile_model binds it afresh)
  std::optional<std::array<double, 3>> position;
  int triangle = -1;                         // index into boundary_triangles(tet mesh); -1: not bound
  std::array<double, 3> barycentric{1.0 / 3, 1.0 / 3, 1.0 / 3};  // sums to 1, each >= 0
  // a point given by position is that position: where it last bound is not part of it
  bool operator==(const CablePoint& o) const {
    return position == o.position && (position || (triangle == o.triangle && barycentric == o.barycentric));
  }
};
// a cable point at a rest-frame position (bound when the model compiles)
inline CablePoint cable_point_at(double x, double y, double z) {
  CablePoint p;
  p.position = std::array<double, 3>{x, y, z};
  return p;
}

struct CableSpec {
  std::string name;
  std::vector<CablePoint> points;  // at least 2
  double stiffness = 2000.0;       // [N/m] of the one-sided spring
  std::optional<double> assembly_length;  // alpha0 [m]; default: the rest-shape length
  bool operator==(const CableSpec&) const = default;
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
  bool operator==(const MotorSpec&) const = default;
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
  // by friction creeps at most about it (1e-5: under 0.05 mm in 5 s, the 200 random blocks of
  // tests/engine/sim/coulomb_test.cpp); smaller holds tighter and costs Newton iterations
  // (BENCHMARKS.md has what it costs)
  double coulomb_slip_speed = 1e-5;
  double stiffness = 2000.0;       // [N/m] of the one-sided normal penalty per node
  double incline_deg = 0.0;        // ground tilt, realized by rotating gravity about +z
  bool operator==(const GroundSpec&) const = default;
};

struct SimulationSpec {
  double time_step = 0.033;        // h [s]
  int steps = 168;                 // default rollout length
  double gravity = 9.81;           // [m/s^2]
  int max_newton_iterations = 30;  // factorizations per step while Newton struggles (to 4x while each still lowers the energy)
  double newton_tolerance = 1e-6;  // residual force per node relative to the robot's weight
  bool operator==(const SimulationSpec&) const = default;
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
  bool operator==(const RobotSpec&) const = default;
};

// ---------------------------------------------------------------- the robot file's fields
// Each stored struct lists its fields once (common/field.hpp): key, unit, label, range and
// why the bound is there. The reader, the writer, validate_robot's range checks, the editor's
// field widgets, the generated reference (docs/robot-file.md) and the round-trip tests all
// walk these lists; validate_robot adds only what relates fields to each other.

inline std::span<const EnumWord<FrictionModel>> enum_words(FrictionModel) {
  static constexpr EnumWord<FrictionModel> w[] = {{FrictionModel::kPaper, "paper"}, {FrictionModel::kCoulomb, "coulomb"}};
  return w;
}

// the import and meshing options a robot file stores (the rest are the caller's)
template <class V, FieldsOf<ImportOptions> T>
void visit_fields(V& v, T& o) {
  v(Field("unit_scale").named("Unit scale").about("file units to metres (0.001 for files in mm)")
        .ge(1e-9, "0.001 for files in mm, 1e-06 for files in micrometres").le(1e3, "file units larger than a kilometre?"),
    o.unit_scale);
  v(Field("up_axis").named("Up axis").about("the file axis that points up, with its sign"), o.up_axis);
  v(Field("forward_axis").named("Forward axis").about("the file axis turned to +x, the walking direction; absent: the file's x (its -y when x is up)"), o.forward_axis);
}
template <class V, FieldsOf<TetrahedralizeOptions> T>
void visit_fields(V& v, T& o) {
  v(Field("max_radius_edge_ratio").named("Max radius-edge ratio").ge(1.0).le(1e6, "larger bounds mean no bound"), o.max_radius_edge_ratio);
  v(Field("max_volume").named("Max tet volume").in("m^3").ge(0.0).le(1e9, "0 means no bound"), o.max_volume);
  v(Field("keep_surface").named("Keep surface").about("do not split boundary faces"), o.keep_surface);
}

template <class V, FieldsOf<BodySpec> T>
void visit_fields(V& v, T& b) {
  // (only_if reads tet_mesh as each line runs: the reader has read it by then)
  constexpr const char* kSurfaceOnly = "only applies to a surface_mesh body (this body is a tet_mesh)";
  v(Field("tet_mesh").named("Tet mesh").about("a Medit .mesh file, relative to the robot file").nonempty().omit_default(), b.tet_mesh_path);
  v(Field("surface_mesh").named("Surface mesh").about("a surface mesh tetrahedralized when the model compiles").nonempty().omit_default(), b.surface_mesh_path);
  v(Field("import").named("Import").only_if(b.tet_mesh_path.empty(), kSurfaceOnly), b.import_options);
  v(Field("tetrahedralize").named("Tetrahedralize").only_if(b.tet_mesh_path.empty(), kSurfaceOnly), b.tet_options);
}

template <class V, FieldsOf<MaterialSpec> T>
void visit_fields(V& v, T& m) {
  v(Field("youngs_modulus").named("Young's modulus").in("Pa").about("stiffness of the body material; the paper's foam is about 30 kPa").required().gt(0).le(1e12, "stiffer than diamond; check the unit, Pa"), m.youngs_modulus);
  v(Field("poisson_ratio").named("Poisson's ratio").about("compressibility: 0 compresses freely, near 0.5 is nearly incompressible (slower to simulate)").required().gt(-1.0).lt(0.5), m.poisson_ratio);
  v(Field("density").named("Density").in("kg/m^3").about("mass per volume of the body").required().gt(0).le(1e5, "denser than any material; check the unit, kg/m^3"), m.density);
  v(Field("damping").named("Damping").in("Pa s").about("Kelvin-Voigt viscosity of the foam; 0: the paper's model")
        .ge(0).le(1e9, "check the unit, Pa s (foams: about 1-1000)").omit_default(), m.damping);
}

template <class V, FieldsOf<MarkerSpec> T>
void visit_fields(V& v, T& m) {
  v(Field("name").named("Name").required().nonempty(), m.name);
  v(Field("position").named("Position").in("m").required().shaped("[x, y, z] in metres").within(-1e3, 1e3), m.position);
}

template <class V, FieldsOf<MotorMassSpec> T>
void visit_fields(V& v, T& m) {
  v(Field("mass").named("Motor assembly mass").in("kg").about("motors, controllers and battery: spread evenly over the carrying nodes").ge(0).le(1e4, "check the unit, kg"), m.mass);
  v(Field("nodes").named("Carrying nodes").about("node indices; empty: the nodes within top_band of the highest").ge(0), m.nodes);
  v(Field("top_band").named("Top band").in("m").about("every node within this distance below the highest node carries the assembly").ge(0).le(1e3, "check the unit, m"), m.top_band);
}

template <class V, FieldsOf<CablePoint> T>
void visit_fields(V& v, T& p) {
  constexpr const char* kEither = "give a point either by its position or by a triangle and barycentric weights, not both";
  v(Field("position").named("Position").in("m").shaped("[x, y, z] in metres")
        .about("rest frame, on the body's surface: bound to the closest surface point when the model compiles (kept through re-meshing)").within(-1e3, 1e3),
    p.position);
  v(Field("triangle").named("Boundary triangle").about("instead of a position: an index into the tet mesh's boundary triangles (sorted by their node triples), renumbered when the body is re-meshed")
        .required().ge(0, "an index into the boundary triangles; or give the point's position").only_if(!p.position, kEither), p.triangle);
  v(Field("barycentric").named("Barycentric weights").shaped("3 numbers summing to 1").only_if(!p.position, kEither), p.barycentric);
}

template <class V, FieldsOf<CableSpec> T>
void visit_fields(V& v, T& c) {
  v(Field("name").named("Name").required().nonempty(), c.name);
  v(Field("stiffness").named("Stiffness").in("N/m").gt(0).le(1e9, "check the unit, N/m"), c.stiffness);
  v(Field("assembly_length").named("Assembly length").in("m").about("alpha0; absent: the rest-shape length")
        .gt(0).le(1e3, "check the unit, m"), c.assembly_length);
  v(Field("points").named("Points").required(), c.points);
}

template <class V, FieldsOf<MotorHardwareSpec> T>
void visit_fields(V& v, T& h) {
  v(Field("address").named("Controller address").about("packet-serial address 128..135 (0x80..0x87)").hex(), h.address);
  v(Field("channel").named("Channel").about("1 (M1) or 2 (M2)"), h.channel);
  v(Field("counts_per_revolution").named("Encoder counts per revolution").gt(0), h.counts_per_revolution);
  v(Field("direction").named("Direction").about("+1 or -1: the sign of the counts that wind cable in"), h.direction);
  v(Field("max_speed_rpm").named("Max speed").in("rpm").gt(0), h.max_speed_rpm);
}

template <class V, FieldsOf<MotorSpec> T>
void visit_fields(V& v, T& m) {
  v(Field("name").named("Name").required().nonempty(), m.name);
  v(Field("cables").named("Cables").about("indices of the cables it drives").required(), m.cables);
  v(Field("spool_radius").named("Spool radius").in("m").gt(0).le(10.0, "check the unit, m"), m.spool_radius);
  v(Field("min_contraction").named("Min contraction").in("m").within(-1e3, 1e3), m.min_contraction);
  v(Field("max_contraction").named("Max contraction").in("m").within(-1e3, 1e3), m.max_contraction);
  v(Field("mirror").named("Mirror partner").about("motor index for bilateral symmetry; null or -1: none").none(-1)
        .ge(-1, "a motor index, or -1 (or null) for none"), m.mirror);
  v(Field("hardware").named("Hardware").omit_default(), m.hardware);
}

template <class V, FieldsOf<SerialSpec> T>
void visit_fields(V& v, T& s) {
  v(Field("port").named("Port").nonempty(), s.port);
  v(Field("baud").named("Baud rate").within(1200, 4000000), s.baud);
  v(Field("timeout").named("Serial timeout").in("s").about("motors stop when the host is silent this long; 0 disables it")
        .ge(0).le(25.5, "RoboClaw command 14 counts tenths up to 255"), s.timeout);
}

template <class V, FieldsOf<GroundSpec> T>
void visit_fields(V& v, T& g) {
  v(Field("enabled").named("Ground"), g.enabled);
  v(Field("friction_model").named("Friction law").about("paper: viscous (the paper's); coulomb: sticks below mu_c N"), g.friction_model);
  v(Field("friction").named("Friction (paper)").in("1/m").about("tangential penalty mu: energy mu * N_prev * |dx_t|^2 (0 is frictionless)").ge(0).le(1e9, "check the unit, 1/m"), g.friction);
  v(Field("coulomb_friction").named("Friction coefficient (Coulomb)").about("mu_c: the friction force is at most mu_c N").ge(0).le(100.0, "a dimensionless coefficient, typically 0.2-1.5"), g.coulomb_friction);
  v(Field("coulomb_slip_speed").named("Slip speed (Coulomb)").in("m/s").about("below it the Coulomb force is smoothed to zero at rest; smaller holds tighter and costs Newton iterations").gt(0).le(1.0, "check the unit, m/s"), g.coulomb_slip_speed);
  v(Field("stiffness").named("Contact stiffness").in("N/m").ge(0).le(1e12, "check the unit, N/m"), g.stiffness);
  v(Field("incline_deg").named("Incline").in("deg").gt(-90.0).lt(90.0), g.incline_deg);
}

template <class V, FieldsOf<SimulationSpec> T>
void visit_fields(V& v, T& s) {
  v(Field("time_step").named("Time step").in("s").gt(0).le(1.0), s.time_step);
  v(Field("steps").named("Steps").ge(1).le(1000000, "a million steps is hours of motion"), s.steps);
  v(Field("gravity").named("Gravity").in("m/s^2").ge(0).le(1e3, "a hundred g; check the unit, m/s^2"), s.gravity);
  v(Field("max_newton_iterations").named("Max Newton iterations").ge(1).le(1000, "Newton converges in tens of iterations or not at all"), s.max_newton_iterations);
  v(Field("newton_tolerance").named("Newton tolerance").about("residual force per node relative to the robot's weight")
        .gt(0).le(1.0, "it is relative to the robot's weight"), s.newton_tolerance);
}

// the file's top level, after "format" and "version" (read first, see robot_json.cpp)
template <class V, FieldsOf<RobotSpec> T>
void visit_fields(V& v, T& r) {
  v(Field("name").named("Name").required().nonempty(), r.name);
  v(Field("description").named("Description"), r.description);
  v(Field("body").named("Body").required(), r.body);
  v(Field("material").named("Material").required(), r.material);
  v(Field("motor_mass").named("Motor assembly"), r.motor_mass);
  v(Field("cables").named("Cables").required(), r.cables);
  v(Field("motors").named("Motors").required(), r.motors);
  v(Field("markers").named("Markers").omit_default(), r.markers);
  v(Field("ground").named("Ground"), r.ground);
  v(Field("simulation").named("Simulation"), r.simulation);
  v(Field("serial").named("Serial line").omit_default(), r.serial);
  v(Field("gaits").named("Gaits"), r.gaits);
}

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
