#pragma once
// compile: RobotSpec (editable) -> Model (immutable, precomputed).
// Everything that depends on the mesh is checked here: cable triangles exist,
// motor-mass nodes exist, tets are positively oriented and not flat.
#include <memory>

#include "common/result.hpp"
#include "mesh/mesh.hpp"
#include "model/parameters.hpp"
#include "model/model.hpp"
#include "spec/robot_spec.hpp"

namespace sinew {

// loads or tetrahedralizes the body as the spec says (paths relative to spec.base_dir)
Result<TetMesh> load_body_mesh(const RobotSpec& spec);

// compiles with a given tet mesh (tests, the editor after meshing)
Result<std::shared_ptr<const Model>> compile_model(const RobotSpec& spec, const TetMesh& mesh);

// load_body_mesh + compile_model
Result<std::shared_ptr<const Model>> compile_model(const RobotSpec& spec);

// How far off the surface a point given by position (a cable point, a marker) may be and
// still bind to the closest surface point: 10% of the body's length, at least 5 mm [m]
double binding_reach(const TetMesh& mesh);

// the boundary triangle and weights a cable point binds to on the rest shape: a position
// binds to the closest surface point (refused beyond binding_reach, with the distance and
// the nearest surface point); a triangle is checked to exist. `what` names the point.
Result<CablePoint> bind_cable_point(const CablePoint& point, const TetMesh& mesh, const RowMatrixX3i& surface,
                                    const std::string& what);

// every cable point given by position bound afresh on this mesh (triangle and barycentric
// set to where each binds, the closest surface point, however far off): the editor's drawing
void refresh_cable_bindings(RobotSpec& spec, const TetMesh& mesh, const RowMatrixX3i& surface);

// Lame parameters from Young's modulus [Pa] and Poisson ratio
double lame_mu(double youngs_modulus, double poisson_ratio);
double lame_lambda(double youngs_modulus, double poisson_ratio);

}  // namespace sinew
