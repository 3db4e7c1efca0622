#include "model/compile.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <set>

#include <Eigen/Dense>

#include "mesh/mesh_io.hpp"
#include "mesh/surface_query.hpp"
#include "model/block_pattern.hpp"

namespace sinew {
namespace {

// two barycentric points of (possibly different) surface triangles at the same combination of nodes
bool same_surface_point(const std::array<int, 3>& na, const Eigen::Vector3d& wa, const std::array<int, 3>& nb,
                        const Eigen::Vector3d& wb) {
  auto weight_of = [](const std::array<int, 3>& n, const Eigen::Vector3d& w, int node) {
    double s = 0;
    for (int a = 0; a < 3; ++a)
      if (n[a] == node) s += w[a];
    return s;
  };
  for (int a = 0; a < 3; ++a) {
    if (std::abs(weight_of(na, wa, na[a]) - weight_of(nb, wb, na[a])) > 1e-9) return false;
    if (std::abs(weight_of(na, wa, nb[a]) - weight_of(nb, wb, nb[a])) > 1e-9) return false;
  }
  return true;
}

}  // namespace
namespace {

std::string resolve(const RobotSpec& spec, const std::string& path) {
  std::filesystem::path p(path);
  if (p.is_absolute() || spec.base_dir.empty()) return p.string();
  return (std::filesystem::path(spec.base_dir) / p).string();
}

}  // namespace

double lame_mu(double E, double nu) { return E / (2 * (1 + nu)); }
double lame_lambda(double E, double nu) { return E * nu / ((1 + nu) * (1 - 2 * nu)); }

Eigen::VectorXd Model::rest_positions() const {
  Eigen::VectorXd x(num_dofs());
  for (int i = 0; i < num_nodes(); ++i) x.segment<3>(3 * i) = mesh.nodes.row(i).transpose();
  return x;
}

std::vector<Eigen::Vector3d> cable_point_positions(const Model& model, int cable, const Eigen::VectorXd& x) {
  const CableModel& c = model.cables[cable];
  std::vector<Eigen::Vector3d> p(c.point_nodes.size(), Eigen::Vector3d::Zero());
  for (size_t j = 0; j < p.size(); ++j)
    for (int a = 0; a < 3; ++a) p[j] += c.point_weights[j][a] * x.segment<3>(3 * c.point_nodes[j][a]);
  return p;
}

Eigen::Vector3d marker_position(const Model& model, int marker, const Eigen::VectorXd& x) {
  const MarkerModel& mk = model.markers[marker];
  Eigen::Vector3d p = Eigen::Vector3d::Zero();
  for (int a = 0; a < 3; ++a) p += mk.weights[a] * x.segment<3>(3 * mk.nodes[a]);
  return p;
}

Eigen::Vector3d center_of_mass(const Model& model, const Eigen::VectorXd& x) {
  Eigen::Vector3d c = Eigen::Vector3d::Zero();
  double m = 0;
  for (int i = 0; i < model.num_nodes(); ++i) {
    c += model.node_mass[i] * x.segment<3>(3 * i);
    m += model.node_mass[i];
  }
  return m > 0 ? Eigen::Vector3d(c / m) : c;
}

namespace {
// s and c of heading_angle, and the rest positions about the rest centre of mass
void heading_sums(const Model& m, const Eigen::VectorXd& x, double& s, double& c, Eigen::VectorXd& p) {
  p = m.rest_positions();
  const Eigen::Vector3d c0 = center_of_mass(m, p), c1 = center_of_mass(m, x);
  s = c = 0;
  for (int i = 0; i < m.num_nodes(); ++i) {
    p.segment<3>(3 * i) -= c0;
    const Eigen::Vector3d pi = p.segment<3>(3 * i), q = x.segment<3>(3 * i) - c1;
    s += m.node_mass[i] * (pi.x() * q.z() - pi.z() * q.x());
    c += m.node_mass[i] * (pi.x() * q.x() + pi.z() * q.z());
  }
}
}  // namespace

double heading_angle(const Model& m, const Eigen::VectorXd& x) {
  double s, c;
  Eigen::VectorXd p;
  heading_sums(m, x, s, c, p);
  return std::atan2(s, c);
}

Eigen::VectorXd heading_angle_gradient(const Model& m, const Eigen::VectorXd& x) {
  double s, c;
  Eigen::VectorXd p;
  heading_sums(m, x, s, c, p);
  // q_i = x_i - COM(x), and sum_i m_i p_i = 0, so ds/dx_i = m_i (-p_z, 0, p_x), dc/dx_i = m_i (p_x, 0, p_z)
  const double r2 = std::max(s * s + c * c, 1e-300);
  Eigen::VectorXd g(x.size());
  for (int i = 0; i < m.num_nodes(); ++i) {
    const Eigen::Vector3d pi = p.segment<3>(3 * i);
    const Eigen::Vector3d ds(-pi.z(), 0, pi.x()), dc(pi.x(), 0, pi.z());
    g.segment<3>(3 * i) = m.node_mass[i] * (c * ds - s * dc) / r2;
  }
  return g;
}

double binding_reach(const TetMesh& mesh) {
  const double length = mesh.nodes.rows() ? mesh.nodes.col(0).maxCoeff() - mesh.nodes.col(0).minCoeff() : 0.0;
  return std::max(0.1 * length, 5e-3);
}

Result<CablePoint> bind_cable_point(const CablePoint& point, const TetMesh& mesh, const RowMatrixX3i& surface,
                                    const std::string& what) {
  if (!point.position) {
    if (point.triangle < 0 || point.triangle >= surface.rows())
      return Error::invalid(what + ".triangle: " + std::to_string(point.triangle) + " does not exist (the body surface has " +
                            std::to_string(surface.rows()) + " triangles); a point given by its \"position\" [x, y, z] "
                            "survives re-meshing");
    return point;
  }
  const auto& q = *point.position;
  const Eigen::Vector3d p(q[0], q[1], q[2]);
  const SurfacePoint sp = closest_surface_point(mesh.nodes, surface, p);
  if (sp.triangle < 0) return Error::invalid(what + ": the body has no surface to bind it to");
  const double reach = binding_reach(mesh), off = (sp.position - p).norm();
  if (off > reach) {
    char b[400];
    std::snprintf(b, sizeof b,
                  "%s.position (%.4f, %.4f, %.4f) is %.1f mm from the body's surface (the closest surface point is at "
                  "%.4f, %.4f, %.4f m; at most %.1f mm off binds); cable points are given in the robot's rest frame, "
                  "in metres, on the body",
                  what.c_str(), p.x(), p.y(), p.z(), off * 1e3, sp.position.x(), sp.position.y(), sp.position.z(),
                  reach * 1e3);
    return Error::invalid(b);
  }
  CablePoint out = point;
  out.triangle = sp.triangle;
  out.barycentric = sp.barycentric;
  return out;
}

void refresh_cable_bindings(RobotSpec& spec, const TetMesh& mesh, const RowMatrixX3i& surface) {
  if (surface.rows() == 0) return;
  for (CableSpec& c : spec.cables)
    for (CablePoint& pt : c.points) {
      if (!pt.position) continue;
      const SurfacePoint sp = closest_surface_point(mesh.nodes, surface, Eigen::Vector3d((*pt.position)[0], (*pt.position)[1], (*pt.position)[2]));
      pt.triangle = sp.triangle;
      pt.barycentric = sp.barycentric;
    }
}

Eigen::VectorXd up_vector_weights(const Model& m) {
  const Eigen::VectorXd X = m.rest_positions();
  const Eigen::Vector3d c0 = center_of_mass(m, X);
  Eigen::Matrix3d P = Eigen::Matrix3d::Zero();
  for (int i = 0; i < m.num_nodes(); ++i) {
    const Eigen::Vector3d p = X.segment<3>(3 * i) - c0;
    P += m.node_mass[i] * p * p.transpose();
  }
  const Eigen::Vector3d w = P.ldlt().solve(Eigen::Vector3d::UnitY());
  Eigen::VectorXd a(m.num_nodes());
  for (int i = 0; i < m.num_nodes(); ++i) a[i] = m.node_mass[i] * (X.segment<3>(3 * i) - c0).dot(w);
  return a;  // sums to zero: u does not move with the body
}

Eigen::Vector3d up_vector(const Eigen::VectorXd& a, const Eigen::VectorXd& x) {
  Eigen::Vector3d u = Eigen::Vector3d::Zero();
  for (Eigen::Index i = 0; i < a.size(); ++i) u += a[i] * x.segment<3>(3 * i);
  return u;
}

Eigen::Vector3d up_vector(const Model& m, const Eigen::VectorXd& x) { return up_vector(up_vector_weights(m), x); }

double tilt_deg(const Model& m, const Eigen::VectorXd& x) {
  // Kabsch: R maximizing sum_i m_i q_i . R p_i, from the SVD of sum_i m_i q_i p_i^T
  const Eigen::VectorXd X = m.rest_positions();
  const Eigen::Vector3d c0 = center_of_mass(m, X), c1 = center_of_mass(m, x);
  Eigen::Matrix3d A = Eigen::Matrix3d::Zero();
  for (int i = 0; i < m.num_nodes(); ++i)
    A += m.node_mass[i] * (x.segment<3>(3 * i) - c1) * (X.segment<3>(3 * i) - c0).transpose();
  Eigen::JacobiSVD<Eigen::Matrix3d> svd(A, Eigen::ComputeFullU | Eigen::ComputeFullV);
  Eigen::Matrix3d D = Eigen::Matrix3d::Identity();
  D(2, 2) = (svd.matrixU() * svd.matrixV().transpose()).determinant() < 0 ? -1 : 1;
  const Eigen::Matrix3d R = svd.matrixU() * D * svd.matrixV().transpose();
  return std::acos(std::max(-1.0, std::min(1.0, R(1, 1)))) * 180 / M_PI;  // angle between R e_y and e_y
}

Result<TetMesh> load_body_mesh(const RobotSpec& spec) {
  if (!spec.body.tet_mesh_path.empty()) {
    auto mesh = read_medit(resolve(spec, spec.body.tet_mesh_path));
    if (!mesh) return Error{mesh.error().code, "body.tet_mesh: " + mesh.error().message};
    return mesh;
  }
  if (spec.body.surface_mesh_path.empty())
    return Error::invalid("body: give either 'tet_mesh' or 'surface_mesh'");
  auto surface = import_surface(resolve(spec, spec.body.surface_mesh_path), spec.body.import_options);
  if (!surface) return Error{surface.error().code, "body.surface_mesh: " + surface.error().message};
  auto tets = tetrahedralize(*surface, spec.body.tet_options);
  if (!tets) return Error{tets.error().code, "body.tetrahedralize: " + tets.error().message};
  return tets;
}

Result<std::shared_ptr<const Model>> compile_model(const RobotSpec& spec) {
  auto mesh = load_body_mesh(spec);
  if (!mesh) return mesh.error();
  return compile_model(spec, *mesh);
}

Result<std::shared_ptr<const Model>> compile_model(const RobotSpec& spec, const TetMesh& mesh) {
  // the mesh is given: the spec need not name its file (a design meshed in the editor, unsaved)
  if (auto st = validate_robot(spec, BodySource::kGiven); !st) return st.error();
  auto model = std::make_shared<Model>();
  Model& m = *model;
  m.name = spec.name;
  m.mesh = mesh;
  const int N = static_cast<int>(mesh.nodes.rows());
  const int T = static_cast<int>(mesh.tets.rows());
  if (N < 4 || T < 1) return Error::invalid("body: the tet mesh is empty (" + std::to_string(N) + " nodes, " +
                                            std::to_string(T) + " tets)");
  if (!mesh.nodes.allFinite()) return Error::invalid("body: the tet mesh has non-finite node coordinates");
  if (mesh.tets.minCoeff() < 0 || mesh.tets.maxCoeff() >= N)
    return Error::invalid("body: a tet refers to a node that does not exist");

  // rest shapes, volumes, lumped mass (each tet gives a quarter of its mass to each node)
  m.mu = lame_mu(spec.material.youngs_modulus, spec.material.poisson_ratio);
  m.lambda = lame_lambda(spec.material.youngs_modulus, spec.material.poisson_ratio);
  m.youngs_modulus = spec.material.youngs_modulus;
  m.poisson_ratio = spec.material.poisson_ratio;
  m.density = spec.material.density;
  m.damping = spec.material.damping;
  m.rest_shape_inverse.resize(T);
  m.rest_volume.resize(T);
  m.node_mass = Eigen::VectorXd::Zero(N);
  m.node_volume = Eigen::VectorXd::Zero(N);
  for (int t = 0; t < T; ++t) {
    Eigen::Matrix3d Dm;
    for (int c = 0; c < 3; ++c) Dm.col(c) = (mesh.nodes.row(mesh.tets(t, c + 1)) - mesh.nodes.row(mesh.tets(t, 0))).transpose();
    const double vol = Dm.determinant() / 6.0;
    if (!(vol > 0))
      return Error::invalid("body: tet " + std::to_string(t) + " is inverted or flat (volume " + std::to_string(vol) +
                            " m^3); re-mesh the body");
    m.rest_shape_inverse[t] = Dm.inverse();
    m.rest_volume[t] = vol;
    for (int c = 0; c < 4; ++c) m.node_volume[mesh.tets(t, c)] += vol / 4;
  }
  m.node_mass = spec.material.density * m.node_volume;
  m.body_mass = m.node_mass.sum();
  m.body_length = mesh.nodes.col(0).maxCoeff() - mesh.nodes.col(0).minCoeff();

  // boundary surface, the triangles cables refer to; its nodes are the contact nodes
  m.surface = boundary_triangles(mesh);
  {
    std::set<int> b(m.surface.data(), m.surface.data() + m.surface.size());
    m.contact_nodes.assign(b.begin(), b.end());
  }

  // motor assembly: extra mass spread over the chosen (default: topmost) nodes
  if (spec.motor_mass.mass > 0) {
    if (!spec.motor_mass.nodes.empty()) {
      for (size_t k = 0; k < spec.motor_mass.nodes.size(); ++k) {
        const int n = spec.motor_mass.nodes[k];
        if (n < 0 || n >= N)
          return Error::invalid("motor_mass.nodes[" + std::to_string(k) + "]: node " + std::to_string(n) +
                                " does not exist (the mesh has " + std::to_string(N) + " nodes)");
      }
      m.motor_nodes = spec.motor_mass.nodes;
    } else {
      const double top = mesh.nodes.col(1).maxCoeff();
      for (int i = 0; i < N; ++i)
        if (mesh.nodes(i, 1) >= top - spec.motor_mass.top_band) m.motor_nodes.push_back(i);
    }
    std::sort(m.motor_nodes.begin(), m.motor_nodes.end());
    m.motor_nodes.erase(std::unique(m.motor_nodes.begin(), m.motor_nodes.end()), m.motor_nodes.end());
    for (int n : m.motor_nodes) m.node_mass[n] += spec.motor_mass.mass / m.motor_nodes.size();
    m.motor_mass = spec.motor_mass.mass;
  }

  // motors first, so cables know their driver
  for (const auto& ms : spec.motors) {
    MotorModel mm;
    mm.name = ms.name;
    mm.cables = ms.cables;
    mm.spool_radius = ms.spool_radius;
    mm.min_contraction = ms.min_contraction;
    mm.max_contraction = ms.max_contraction;
    mm.mirror = ms.mirror;
    m.motors.push_back(mm);
  }

  // cables: surface-bound points -> node triples and weights
  const Eigen::VectorXd X = m.rest_positions();
  for (size_t ci = 0; ci < spec.cables.size(); ++ci) {
    const CableSpec& cs = spec.cables[ci];
    CableModel c;
    c.name = cs.name;
    c.spring.stiffness = cs.stiffness;
    c.spring.delta = 1e-3;
    c.segment_smoothing = 1e-5 * std::max(m.body_length, 1e-3);
    for (size_t j = 0; j < cs.points.size(); ++j) {
      auto bound = bind_cable_point(cs.points[j], mesh, m.surface,
                                    "cables[" + std::to_string(ci) + "].points[" + std::to_string(j) + "]");
      if (!bound) return bound.error();
      const CablePoint& pt = *bound;
      std::array<int, 3> tri{m.surface(pt.triangle, 0), m.surface(pt.triangle, 1), m.surface(pt.triangle, 2)};
      const Eigen::Vector3d w(pt.barycentric[0], pt.barycentric[1], pt.barycentric[2]);
      // a point on an edge or vertex shared with the previous point's triangle, at the same
      // place (clicked twice, or routed across the edge), is the same point: its zero-length
      // segment would only add a kink (the direction of a null vector) to the cable length
      if (!c.point_nodes.empty() && same_surface_point(c.point_nodes.back(), c.point_weights.back(), tri, w)) continue;
      c.point_nodes.push_back(tri);
      c.point_weights.push_back(w);
      c.nodes.insert(c.nodes.end(), tri.begin(), tri.end());
    }
    std::sort(c.nodes.begin(), c.nodes.end());
    c.nodes.erase(std::unique(c.nodes.begin(), c.nodes.end()), c.nodes.end());
    m.cables.push_back(std::move(c));
    m.cables.back().assembly_length = cs.assembly_length ? *cs.assembly_length : cable_length(m, static_cast<int>(ci), X);
  }
  for (int mi = 0; mi < m.num_motors(); ++mi)
    for (int ci : m.motors[mi].cables) m.cables[ci].motor = mi;
  // a motor may not pull in more cable than there is: alpha = alpha0 - u would turn negative
  // (a fixed millimetre range sized for 13 cm robots does that on a small design's legs)
  for (int mi = 0; mi < m.num_motors() && mi < static_cast<int>(spec.motors.size()); ++mi)
    for (int ci : m.motors[mi].cables) {
      const double L = m.cables[ci].assembly_length, u = spec.motors[mi].max_contraction;
      if (u < L) continue;
      char b[400];
      std::snprintf(b, sizeof b,
                    "motors[%d] (\"%s\"): max_contraction %.1f mm pulls in more than cable \"%s\" is long (%.1f mm at "
                    "rest), so its rest length would turn negative; set it below %.1f mm (the paper's robots pull in at "
                    "most half a cable's length: %.1f mm here)",
                    mi, spec.motors[mi].name.c_str(), u * 1e3, spec.cables[ci].name.c_str(), L * 1e3, L * 1e3, 0.5 * L * 1e3);
      return Error::invalid(b);
    }

  // markers: each bound to the closest point of the rest surface
  for (size_t k = 0; k < spec.markers.size(); ++k) {
    const MarkerSpec& ms = spec.markers[k];
    const Eigen::Vector3d p(ms.position[0], ms.position[1], ms.position[2]);
    const SurfacePoint sp = closest_surface_point(mesh.nodes, m.surface, p);
    if (sp.triangle < 0) return Error::invalid("markers[" + std::to_string(k) + "]: the body has no surface to bind it to");
    MarkerModel mk;
    mk.name = ms.name;
    for (int a = 0; a < 3; ++a) mk.nodes[a] = m.surface(sp.triangle, a);
    mk.weights = Eigen::Vector3d(sp.barycentric[0], sp.barycentric[1], sp.barycentric[2]);
    mk.offset = (sp.position - p).norm();
    const double reach = binding_reach(mesh);
    if (mk.offset > reach) {
      char b[300];
      std::snprintf(b, sizeof b,
                    "markers[%zu] (\"%s\"): %.1f mm from the body's surface (the closest surface point is at %.4f, %.4f, "
                    "%.4f m); markers are given in the robot's rest frame, in metres, on or near the body",
                    k, ms.name.c_str(), mk.offset * 1e3, sp.position.x(), sp.position.y(), sp.position.z());
      return Error::invalid(b);
    }
    m.markers.push_back(std::move(mk));
  }

  // environment: an incline of angle theta rising along +x is gravity rotated about +z
  const double theta = spec.ground.incline_deg * M_PI / 180.0;
  m.gravity = spec.simulation.gravity * Eigen::Vector3d(-std::sin(theta), -std::cos(theta), 0);
  m.ground = spec.ground.enabled;
  m.contact.stiffness = spec.ground.stiffness;
  m.contact.delta = 1e-3;
  m.friction = spec.ground.friction;
  m.coulomb = spec.ground.friction_model == FrictionModel::kCoulomb;
  m.coulomb_friction = spec.ground.coulomb_friction;
  m.coulomb_slip = spec.ground.coulomb_slip_speed * spec.simulation.time_step;

  m.time_step = spec.simulation.time_step;
  m.default_steps = spec.simulation.steps;
  m.max_newton_iterations = spec.simulation.max_newton_iterations;
  m.newton_tolerance = spec.simulation.newton_tolerance;

  // one sparsity pattern for every Hessian of this model: tets plus cable cliques
  std::vector<std::vector<int>> cliques;
  cliques.reserve(T + m.cables.size());
  for (int t = 0; t < T; ++t) cliques.push_back({mesh.tets(t, 0), mesh.tets(t, 1), mesh.tets(t, 2), mesh.tets(t, 3)});
  for (const auto& c : m.cables) cliques.push_back(c.nodes);
  m.pattern = std::make_shared<BlockPattern>(N, cliques);
  return std::shared_ptr<const Model>(model);
}

}  // namespace sinew
