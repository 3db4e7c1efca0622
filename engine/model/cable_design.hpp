#pragma once
// Cable attachment points as design parameters (issue 27, item 3; docs/design.md "Co-design").
//
// The lifted parameterization: every cable point keeps its binding (a boundary triangle and
// barycentric weights w0) and gets two parameters d = (s, t), an offset in its triangle's plane
// along an orthonormal tangent frame (e1, e2) of the rest shape. Its rest position is
//   P(d) = B + s e1 + t e2,  B = sum_a w0_a X_a,
// and its barycentric weights follow affinely, w(d) = w0 + G d (G: 3 by 2, columns summing to
// zero), so that sum_a w_a X_a = P exactly. The cable's rest length follows the points:
//   alpha0(d) = L(X; w(d)) + offset,
// offset = the file's assembly length minus its rest-shape length (0 when the file gives none),
// so a pretensioned or slack cable stays as pretensioned or slack.
// Within one triangle the cable energy is smooth in d; between optimizer iterations a point
// whose offset left its triangle is bound afresh to the closest surface point (rebind_cable_design)
// and the offsets start again from zero: the point slides across edges, one iteration at a time.
#include <array>
#include <memory>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "common/result.hpp"
#include "model/model.hpp"
#include "spec/robot_spec.hpp"

namespace sinew {

// one designable cable point
struct CablePointFrame {
  int cable = 0, point = 0;                 // model cable and point index (model.cables[cable].point_nodes[point])
  std::array<int, 3> nodes{0, 0, 0};        // its triangle's nodes
  Eigen::Vector3d w0 = Eigen::Vector3d::Zero();  // its weights at d = 0
  Eigen::Vector3d base = Eigen::Vector3d::Zero();  // B, its rest position at d = 0 [m]
  Eigen::Vector3d e1 = Eigen::Vector3d::Zero(), e2 = Eigen::Vector3d::Zero();  // tangent frame
  Eigen::Matrix<double, 3, 2> G = Eigen::Matrix<double, 3, 2>::Zero();  // dw/d(s, t) [1/m]
};

struct CableDesign {
  std::vector<CablePointFrame> points;            // parameters 2i, 2i + 1 are points[i]'s (s, t)
  std::vector<std::vector<int>> point_index;      // per cable, per model point: index into points
  std::vector<double> alpha_offset;               // per cable: alpha0 - L(X) at d = 0 [m]
  int num_parameters() const { return 2 * static_cast<int>(points.size()); }
  std::string parameter_name(int p) const;        // "cable centre_front point 2 s"
};

// every point of every cable of the model, at its current binding
CableDesign cable_design(const Model& model);

// a copy of the model with the points moved by d (2 per point [m]): weights w0 + G d and rest
// lengths alpha0(d); everything else (the Hessian pattern, the mass) shared or copied unchanged
std::shared_ptr<const Model> apply_cable_design(const Model& model, const CableDesign& design, const Eigen::VectorXd& d);

// the rest positions P(d) of a cable's points [m]
std::vector<Eigen::Vector3d> design_point_positions(const CableDesign& design, int cable, const Eigen::VectorXd& d);

// the smallest weight of a point's triangle at d: negative once the offset left the triangle
double design_min_weight(const CableDesign& design, int point, const Eigen::VectorXd& d);

// --- what a maker needs -------------------------------------------------------------------

// total turning of a cable at rest: sum over interior points of the angle between consecutive
// segments, smoothed at zero (theta = atan2(sqrt(|a x b|^2 + eps^2 |a|^2 |b|^2), a.b), eps = 1e-3)
// so that it is differentiable everywhere [rad]; `gradient`, if given, gets d/dP per point
double cable_turning(const std::vector<Eigen::Vector3d>& points, std::vector<Eigen::Vector3d>* gradient = nullptr);

// a cable's shortest segment at rest [m]
double cable_min_spacing(const std::vector<Eigen::Vector3d>& points);

// where a cable leaves the body's surface between its points: the largest distance from the
// rest surface of points sampled along its segments (every 1 mm), and where [m]
struct SurfaceDeparture {
  double distance = 0;
  int segment = -1;
  Eigen::Vector3d position = Eigen::Vector3d::Zero();
};
SurfaceDeparture cable_surface_departure(const Model& model, const std::vector<Eigen::Vector3d>& points);

// the robot with the model's cable points moved by d and bound afresh to the closest rest-surface
// point, written by position ({"position": [x, y, z]}); the points of spec cable c are replaced by
// the model's (which dropped exact duplicates). The model must have been compiled from `spec`.
RobotSpec cable_design_spec(const RobotSpec& spec, const Model& model, const CableDesign& design, const Eigen::VectorXd& d,
                            bool by_position);

}  // namespace sinew

namespace sinew {
// every cable point moved by `distance` [m] along the rest surface in a random tangent direction
// (seeded), bound to the closest surface point: a start for co-design measurements
RobotSpec perturb_cable_points(const RobotSpec& spec, const Model& model, double distance, unsigned seed);
}  // namespace sinew
