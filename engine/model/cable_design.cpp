#include "model/cable_design.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <random>

#include <Eigen/Dense>

#include "mesh/surface_query.hpp"

namespace sinew {

std::string CableDesign::parameter_name(int p) const {
  const CablePointFrame& f = points[static_cast<size_t>(p / 2)];
  return "cable " + std::to_string(f.cable) + " point " + std::to_string(f.point) + (p % 2 ? " t" : " s");
}

CableDesign cable_design(const Model& m) {
  CableDesign d;
  const Eigen::VectorXd X = m.rest_positions();
  d.point_index.resize(m.cables.size());
  for (int ci = 0; ci < static_cast<int>(m.cables.size()); ++ci) {
    const CableModel& c = m.cables[ci];
    for (size_t j = 0; j < c.point_nodes.size(); ++j) {
      CablePointFrame f;
      f.cable = ci;
      f.point = static_cast<int>(j);
      f.nodes = c.point_nodes[j];
      f.w0 = c.point_weights[j];
      const Eigen::Vector3d X0 = X.segment<3>(3 * f.nodes[0]), X1 = X.segment<3>(3 * f.nodes[1]),
                            X2 = X.segment<3>(3 * f.nodes[2]);
      f.base = f.w0[0] * X0 + f.w0[1] * X1 + f.w0[2] * X2;
      Eigen::Matrix<double, 3, 2> E;
      E << X1 - X0, X2 - X0;
      const Eigen::Vector3d n = E.col(0).cross(E.col(1)).normalized();
      f.e1 = E.col(0).normalized();
      f.e2 = n.cross(f.e1);
      // [dw1 dw2] = (E^T E)^-1 E^T [e1 e2] (exact: e1, e2 lie in the plane); dw0 = -(dw1 + dw2)
      Eigen::Matrix<double, 3, 2> T;
      T << f.e1, f.e2;
      const Eigen::Matrix2d W = (E.transpose() * E).ldlt().solve(E.transpose() * T);
      f.G.row(1) = W.row(0);
      f.G.row(2) = W.row(1);
      f.G.row(0) = -(W.row(0) + W.row(1));
      d.point_index[ci].push_back(static_cast<int>(d.points.size()));
      d.points.push_back(f);
    }
    d.alpha_offset.push_back(c.assembly_length - cable_length(m, ci, X));
  }
  return d;
}

std::shared_ptr<const Model> apply_cable_design(const Model& m, const CableDesign& design, const Eigen::VectorXd& d) {
  auto out = std::make_shared<Model>(m);
  for (size_t i = 0; i < design.points.size(); ++i) {
    const CablePointFrame& f = design.points[i];
    out->cables[f.cable].point_weights[f.point] = f.w0 + f.G * d.segment<2>(2 * static_cast<Eigen::Index>(i));
  }
  const Eigen::VectorXd X = m.rest_positions();
  for (int ci = 0; ci < static_cast<int>(out->cables.size()); ++ci)
    out->cables[ci].assembly_length = cable_length(*out, ci, X) + design.alpha_offset[ci];
  return out;
}

std::vector<Eigen::Vector3d> design_point_positions(const CableDesign& design, int cable, const Eigen::VectorXd& d) {
  std::vector<Eigen::Vector3d> p;
  for (int i : design.point_index[cable]) {
    const CablePointFrame& f = design.points[i];
    p.push_back(f.base + d[2 * i] * f.e1 + d[2 * i + 1] * f.e2);
  }
  return p;
}

double design_min_weight(const CableDesign& design, int point, const Eigen::VectorXd& d) {
  const CablePointFrame& f = design.points[point];
  return (f.w0 + f.G * d.segment<2>(2 * point)).minCoeff();
}

double cable_turning(const std::vector<Eigen::Vector3d>& p, std::vector<Eigen::Vector3d>* gradient) {
  constexpr double eps2 = 1e-6;
  if (gradient) gradient->assign(p.size(), Eigen::Vector3d::Zero());
  double total = 0;
  for (size_t j = 1; j + 1 < p.size(); ++j) {
    const Eigen::Vector3d a = p[j] - p[j - 1], b = p[j + 1] - p[j];
    const double aa = a.squaredNorm(), bb = b.squaredNorm(), c = a.dot(b);
    if (aa <= 0 || bb <= 0) continue;
    // n^2 = |a x b|^2 + eps^2 |a|^2 |b|^2 = (1 + eps^2) |a|^2 |b|^2 - c^2 > 0
    const double n = std::sqrt(std::max((1 + eps2) * aa * bb - c * c, 1e-300));
    total += std::atan2(n, c);
    if (!gradient) continue;
    // d theta = (c dn - n dc) / (n^2 + c^2), n^2 + c^2 = (1 + eps^2) |a|^2 |b|^2
    const double r = (1 + eps2) * aa * bb;
    const Eigen::Vector3d dn_da = ((1 + eps2) * bb * a - c * b) / n, dn_db = ((1 + eps2) * aa * b - c * a) / n;
    const Eigen::Vector3d ga = (c * dn_da - n * b) / r, gb = (c * dn_db - n * a) / r;
    (*gradient)[j - 1] -= ga;
    (*gradient)[j] += ga - gb;
    (*gradient)[j + 1] += gb;
  }
  return total;
}

double cable_min_spacing(const std::vector<Eigen::Vector3d>& p) {
  double s = std::numeric_limits<double>::infinity();
  for (size_t j = 0; j + 1 < p.size(); ++j) s = std::min(s, (p[j + 1] - p[j]).norm());
  return s;
}

SurfaceDeparture cable_surface_departure(const Model& m, const std::vector<Eigen::Vector3d>& p) {
  SurfaceDeparture out;
  for (size_t j = 0; j + 1 < p.size(); ++j) {
    const double len = (p[j + 1] - p[j]).norm();
    const int n = std::max(2, static_cast<int>(std::ceil(len / 1e-3)));
    for (int i = 1; i < n; ++i) {
      const Eigen::Vector3d q = p[j] + (p[j + 1] - p[j]) * (static_cast<double>(i) / n);
      const SurfacePoint sp = closest_surface_point(m.mesh.nodes, m.surface, q);
      if (sp.triangle >= 0 && sp.distance > out.distance) {
        out.distance = sp.distance;
        out.segment = static_cast<int>(j);
        out.position = q;
      }
    }
  }
  return out;
}

RobotSpec cable_design_spec(const RobotSpec& spec, const Model& m, const CableDesign& design, const Eigen::VectorXd& d,
                            bool by_position) {
  RobotSpec s = spec;
  for (int ci = 0; ci < static_cast<int>(m.cables.size()) && ci < static_cast<int>(s.cables.size()); ++ci) {
    std::vector<CablePoint> pts;
    std::vector<Eigen::Vector3d> bound;
    for (const Eigen::Vector3d& P : design_point_positions(design, ci, d)) {
      const SurfacePoint sp = closest_surface_point(m.mesh.nodes, m.surface, P);
      bound.push_back(sp.position);
      CablePoint cp;
      if (by_position) cp.position = std::array<double, 3>{sp.position.x(), sp.position.y(), sp.position.z()};
      cp.triangle = sp.triangle;
      cp.barycentric = sp.barycentric;
      pts.push_back(cp);
    }
    s.cables[ci].points = std::move(pts);
    // a given assembly length keeps its offset from the new rest length
    if (s.cables[ci].assembly_length) {
      const double eps = m.cables[ci].segment_smoothing;
      double L = 0;
      for (size_t j = 0; j + 1 < bound.size(); ++j) L += std::sqrt((bound[j + 1] - bound[j]).squaredNorm() + eps * eps) - eps;
      s.cables[ci].assembly_length = L + design.alpha_offset[ci];
    }
  }
  return s;
}

RobotSpec perturb_cable_points(const RobotSpec& spec, const Model& m, double distance, unsigned seed) {
  const CableDesign design = cable_design(m);
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> angle(0, 2 * M_PI);
  Eigen::VectorXd d(design.num_parameters());
  for (int i = 0; i < design.num_parameters() / 2; ++i) {
    const double a = angle(rng);
    d[2 * i] = distance * std::cos(a);
    d[2 * i + 1] = distance * std::sin(a);
  }
  return cable_design_spec(spec, m, design, d, true);
}

}  // namespace sinew
