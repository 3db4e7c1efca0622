#pragma once
// Model: the immutable, compiled form of a robot (MuJoCo's mjModel idea).
// Built once by compile() from a RobotSpec; simulation functions take it by
// const reference and keep everything mutable in their own workspaces.
#include <array>
#include <memory>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "model/penalty.hpp"
#include "mesh/mesh.hpp"

namespace sinew {

class BlockPattern;

// a cable polyline whose points are barycentric combinations of surface nodes
struct CableModel {
  std::string name;
  std::vector<std::array<int, 3>> point_nodes;      // #P node triples
  std::vector<Eigen::Vector3d> point_weights;       // #P barycentric weights
  std::vector<int> nodes;                           // distinct nodes the cable touches, sorted
  OneSidedQuadratic spring;                         // energy Q(Gamma), stiffness [N/m], delta [m]
  double assembly_length = 0;                       // alpha0 [m]
  double segment_smoothing = 0;                     // eps [m]: each segment counts sqrt(|s|^2 + eps^2) - eps
  int motor = -1;                                   // driving motor, -1 if undriven
};

// a motion-capture marker: the closest surface point of the rest shape to its given position
struct MarkerModel {
  std::string name;
  std::array<int, 3> nodes{0, 0, 0};               // the surface triangle's nodes
  Eigen::Vector3d weights{1.0 / 3, 1.0 / 3, 1.0 / 3};  // barycentric weights
  double offset = 0;                               // [m] distance from the given position to the surface
};

struct MotorModel {
  std::string name;
  std::vector<int> cables;
  double spool_radius = 0.005;                      // [m]
  double min_contraction = 0, max_contraction = 0;  // bounds on u [m]
  int mirror = -1;
};

struct Model {
  std::string name;

  // geometry
  TetMesh mesh;                       // rest shape: nodes #N by 3 [m], tets #T by 4
  RowMatrixX3i surface;               // boundary triangles (node indices), the order cables refer to
  int num_nodes() const { return static_cast<int>(mesh.nodes.rows()); }
  int num_dofs() const { return 3 * num_nodes(); }
  Eigen::VectorXd rest_positions() const;  // 3N, node-major (x0 y0 z0 x1 ...)

  // elasticity (Eq. 1): compressible neo-Hookean with Lame parameters
  double mu = 0, lambda = 0;                       // [Pa]
  double youngs_modulus = 0, poisson_ratio = 0;    // what mu and lambda came from
  double density = 0;                              // [kg/m^3]
  double damping = 0;                              // Kelvin-Voigt viscosity eta [Pa s] (energy/damping.hpp); 0: off
  std::vector<Eigen::Matrix3d> rest_shape_inverse; // #T: Dm^-1 with Dm = [X1-X0, X2-X0, X3-X0]
  std::vector<double> rest_volume;                 // #T [m^3]

  // mass: lumped body mass plus motor-assembly mass on the carrying nodes
  Eigen::VectorXd node_mass;                       // #N [kg]
  std::vector<int> motor_nodes;
  Eigen::VectorXd node_volume;                     // #N lumped rest volume [m^3]: node_mass = density * volume + motor share
  double body_mass = 0, motor_mass = 0;            // [kg]
  double total_mass() const { return body_mass + motor_mass; }
  double body_length = 0;                          // extent along x at rest [m] (for body lengths per minute)

  // actuation
  std::vector<CableModel> cables;
  std::vector<MotorModel> motors;
  int num_motors() const { return static_cast<int>(motors.size()); }

  // motion-capture markers (calibration)
  std::vector<MarkerModel> markers;

  // environment
  Eigen::Vector3d gravity{0, -9.81, 0};            // [m/s^2], rotated for an incline
  bool ground = true;                              // ground plane y = 0
  std::vector<int> contact_nodes;                  // boundary nodes that touch the ground
  OneSidedQuadratic contact;                       // Q(-y), stiffness [N/m], delta [m]
  double friction = 0;                             // mu [1/m] (the paper's viscous law)
  bool coulomb = false;                            // the smoothed Coulomb law instead (energy/contact.hpp)
  double coulomb_friction = 0;                     // mu_c, dimensionless
  double coulomb_slip = 1e-7;                      // eps_u = slip speed * h [m]: per-step slip below which it is smoothed

  // Dirichlet constraints: pinned degrees of freedom keep their value from the initial guess
  std::vector<char> pinned;                        // 3N flags (empty: none pinned)
  bool is_pinned(int dof) const { return !pinned.empty() && pinned[dof]; }

  // time stepping and Newton settings
  double time_step = 0.033;                        // h [s]
  int default_steps = 168;
  int max_newton_iterations = 30;
  double newton_tolerance = 1e-6;                  // max residual force per node / robot weight

  // fixed sparsity of every Hessian this model produces (tets + cable cliques)
  std::shared_ptr<const BlockPattern> pattern;
};

// centre of mass of positions x (3N) under the model's masses
Eigen::Vector3d center_of_mass(const Model& model, const Eigen::VectorXd& x);

// the body's heading at x [rad]: the rotation about +y that best maps the rest shape onto x
// (mass-weighted, both about their centres of mass), positive to the left (from +x towards
// +z), 0 in the rest orientation, in (-pi, pi]. psi = atan2(s, c) with
// s = sum_i m_i (p_i.x q_i.z - p_i.z q_i.x), c = sum_i m_i (p_i.x q_i.x + p_i.z q_i.z),
// p the rest and q the current positions about their centres.
double heading_angle(const Model& model, const Eigen::VectorXd& x);
// d psi / dx (3N)
Eigen::VectorXd heading_angle_gradient(const Model& model, const Eigen::VectorXd& x);

// the body's up axis at x: the rest frame's +y carried by the mass-weighted affine map that
// best fits x to the rest shape (both about their centres of mass), u = sum_i a_i x_i with
// a_i = m_i p_i . P^-1 e_y, P = sum_i m_i p_i p_i^T. Linear in x, so du/dx_i = a_i I: a rigid
// rotation R gives R e_y, a squash along y keeps it vertical. The gait objective's upright term
// bounds the lean 1 - u_y/|u| (1 - cos tilt) with it; `up_vector_weights` are the a_i.
Eigen::VectorXd up_vector_weights(const Model& model);
Eigen::Vector3d up_vector(const Model& model, const Eigen::VectorXd& x);
Eigen::Vector3d up_vector(const Eigen::VectorXd& weights, const Eigen::VectorXd& x);

// tilt of a state from upright: the angle between the rest frame's up axis, carried by the
// best-fit rotation of the body (mass-weighted, about the COM), and the ground normal [deg]
double tilt_deg(const Model& model, const Eigen::VectorXd& x);

// a marker's position at x (3N) [m]
Eigen::Vector3d marker_position(const Model& model, int marker, const Eigen::VectorXd& x);

// current length L(x) of a cable polyline
double cable_length(const Model& model, int cable, const Eigen::VectorXd& x);
// the positions of a cable's points at x (3N): #P points, each the barycentric mix of its three nodes [m]
std::vector<Eigen::Vector3d> cable_point_positions(const Model& model, int cable, const Eigen::VectorXd& x);

}  // namespace sinew
