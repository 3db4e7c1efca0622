// The robot file (robots/*.json) <-> RobotSpec, through the JSON archive
// (common/json_archive.hpp) and the field lists of spec/robot_spec.hpp. Parsing is
// strict: unknown keys, wrong types, non-finite numbers, values out of range and
// duplicate keys are errors that name the field by its JSON path. Parsing ends with
// validate_robot, so a returned spec is always complete and valid.
#include <filesystem>
#include <string>

#include "common/atomic_file.hpp"
#include "common/json_archive.hpp"
#include "spec/robot_spec.hpp"

namespace sinew {

namespace {

constexpr const char* kFormat = "sinew-robot";

RobotSpec parse_root(const Json& j) {
  if (!j.is_object()) archive_fail("(top level)", std::string("expected a JSON object, got ") + j.type_name());
  // format and version first: a newer file may legitimately contain keys this build does not know
  if (!j.contains("format")) archive_fail("format", "missing (this does not look like a Sinew robot file)");
  const std::string format = json_string(j.at("format"), "format");
  if (format != kFormat) archive_fail("format", std::string("expected \"") + kFormat + "\", got \"" + format + "\"");
  if (!j.contains("version")) archive_fail("version", "missing");
  const int version = json_int(j.at("version"), "version");
  if (version > kRobotFileVersion) {
    archive_fail("version", "this file was written by a newer Sinew (version " + std::to_string(version) +
                                "); this build reads version " + std::to_string(kRobotFileVersion));
  }
  if (version < 1) archive_fail("version", "must be >= 1, got " + std::to_string(version));
  RobotSpec spec;
  spec.version = version;
  read_fields_or_throw(j, "", spec, {"format", "version"});
  return spec;
}

Result<RobotSpec> parse_robot(const std::string& json_text, bool validate) {
  Result<Json> j = parse_json_text(json_text, "the robot file");
  if (!j) return j.error();
  RobotSpec spec;
  try {
    spec = parse_root(*j);
  } catch (const ArchiveFailure& f) {
    return Error::invalid(f.message);
  } catch (const Json::exception& e) {  // should not happen: every access is checked first
    return Error{ErrorCode::kInternal, std::string("reading the robot file: ") + e.what()};
  }
  if (!validate) return spec;
  if (Status v = validate_robot(spec); !v.ok()) return v.error();
  return spec;
}

bool blank(const std::string& s) { return s.find_first_not_of(" \t\r\n") == std::string::npos; }

}  // namespace

Result<RobotSpec> parse_robot_json(const std::string& json_text) { return parse_robot(json_text, true); }
Result<RobotSpec> parse_robot_json_draft(const std::string& json_text) { return parse_robot(json_text, false); }

std::string robot_to_json(const RobotSpec& spec) {
  Json j;
  j["format"] = kFormat;
  j["version"] = kRobotFileVersion;
  const Json fields = write_fields(spec);
  for (const auto& item : fields.items()) j[item.key()] = item.value();
  return j.dump(2) + "\n";
}

Result<RobotSpec> load_robot(const std::string& path) {
  namespace fs = std::filesystem;
  std::error_code ec;
  const fs::file_status st = fs::status(path, ec);  // other failures (permissions) are reported by read_file
  if (st.type() == fs::file_type::not_found) return Error::io("robot file '" + path + "' does not exist");
  if (fs::is_directory(st)) return Error::io("'" + path + "' is a folder, not a robot file");

  Result<std::string> text = read_file(path);
  if (!text.ok()) return Error::io("cannot read robot file: " + text.error().message);
  if (blank(*text)) return Error::invalid("robot file '" + path + "' is empty (expected a Sinew robot JSON file)");

  Result<RobotSpec> spec = parse_robot_json(*text);
  if (!spec.ok()) return Error{spec.error().code, path + ": " + spec.error().message};

  std::string dir = fs::path(path).parent_path().string();
  spec->base_dir = dir.empty() ? "." : dir;
  return spec;
}

Status save_robot(const std::string& path, const RobotSpec& spec) {
  // never write a file that could not be loaded back
  if (Status v = validate_robot(spec); !v.ok())
    return Error::invalid("not saving '" + path + "': " + v.error().message);
  return write_file_atomic(path, robot_to_json(spec));
}

}  // namespace sinew
