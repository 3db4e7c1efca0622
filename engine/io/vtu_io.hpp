#pragma once
// ParaView animations of a simulated motion: one VTU file per state plus a PVD collection.
#include <string>
#include <vector>

#include <Eigen/Core>

#include "common/result.hpp"
#include "mesh/mesh.hpp"

namespace sinew {

// dir/frame_0000.vtu ... (the tets at each state, with a "displacement" point field
// relative to `rest`) and dir/motion.pvd, a collection with one timestep per state
// (t = k dt). The folder must exist. Files are written atomically.
Status write_vtu_animation(const std::string& dir, const TetMesh& rest, const std::vector<Eigen::VectorXd>& states,
                           double dt);
std::string vtu_frame_name(int frame);  // "frame_0000.vtu"

}  // namespace sinew
