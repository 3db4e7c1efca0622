#pragma once
// One gait as JSON: the robot file's reader and writer for one entry of its
// "gaits" object (spec/robot_json.cpp), for other files that store a gait
// (optimization results, io/result_io.hpp). There is no other gait parser.
#include <string>

#include <nlohmann/json.hpp>

#include "common/result.hpp"
#include "spec/gait_spec.hpp"

namespace sinew {

// every field of visit_gait_fields; empty strings and maps are left out
nlohmann::ordered_json gait_to_json(const GaitSpec& gait);
// the gait called `name` from its object `j`; checks keys, types and ranges
// (validate_gait), not warm_start (which names another gait); `path` names `j` in
// messages ("gaits.walk", "gait.settings")
Result<GaitSpec> gait_from_json(const nlohmann::ordered_json& j, const std::string& name, const std::string& path);

}  // namespace sinew
