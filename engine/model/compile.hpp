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

// Lame parameters from Young's modulus [Pa] and Poisson ratio
double lame_mu(double youngs_modulus, double poisson_ratio);
double lame_lambda(double youngs_modulus, double poisson_ratio);

}  // namespace sinew
