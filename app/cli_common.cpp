#include "cli_common.hpp"

#include <cstdarg>
#include <cstdio>
#include <filesystem>

#include "spec/robot_spec.hpp"

namespace sinew::cli {

int exit_code_for(ErrorCode code) {
  switch (code) {
    case ErrorCode::kInvalidInput:
    case ErrorCode::kIo:
      return kExitBadInput;
    case ErrorCode::kMeshing:
    case ErrorCode::kSolver:
    case ErrorCode::kCancelled:
    case ErrorCode::kInternal:
      return kExitFailed;
  }
  return kExitFailed;
}

int report_error(const std::string& command, const std::string& message, int exit_code) {
  if (command.empty())
    std::fprintf(stderr, "sinew: error: %s\n", message.c_str());
  else
    std::fprintf(stderr, "sinew %s: error: %s\n", command.c_str(), message.c_str());
  return exit_code;
}

int report_error(const std::string& command, const Error& error) {
  return report_error(command, error.message, exit_code_for(error.code));
}

void relocate_body_paths(RobotSpec& spec, const std::string& from_dir, const std::string& out) {
  namespace fs = std::filesystem;
  const fs::path base = fs::absolute(from_dir.empty() ? fs::path(".") : fs::path(from_dir));
  const fs::path to_dir = fs::absolute(fs::path(out)).parent_path();
  for (std::string* path : {&spec.body.tet_mesh_path, &spec.body.surface_mesh_path}) {
    if (path->empty() || fs::path(*path).is_absolute()) continue;
    const fs::path abs = (base / *path).lexically_normal();
    const fs::path rel = abs.lexically_relative(to_dir);
    *path = rel.empty() ? abs.generic_string() : rel.generic_string();
  }
}

Status check_output_file(const std::string& path, const std::string& what) {
  namespace fs = std::filesystem;
  std::error_code ec;
  if (path.empty()) return Error::invalid(what + ": the output path is empty");
  if (fs::is_directory(path, ec))
    return Error::invalid(what + " '" + path + "' is a folder; give a file name, e.g. " +
                          (fs::path(path) / "out.json").string());
  const fs::path parent = fs::path(path).parent_path();
  if (!parent.empty() && !fs::is_directory(parent, ec))
    return Error::invalid(what + " '" + path + "': the folder '" + parent.string() +
                          "' does not exist; create it first or write somewhere else");
  return ok_status();
}

Status ensure_output_folder(const std::string& path, const std::string& what) {
  namespace fs = std::filesystem;
  std::error_code ec;
  if (path.empty()) return Error::invalid(what + ": the folder path is empty");
  if (fs::exists(path, ec) && !fs::is_directory(path, ec))
    return Error::invalid(what + " '" + path + "' is a file, not a folder; choose a folder name");
  fs::create_directories(path, ec);
  if (ec)
    return Error::invalid(what + ": cannot create the folder '" + path + "': " + ec.message() +
                          " (check the permissions or choose another folder)");
  return ok_status();
}

std::string format(const char* fmt, ...) {
  va_list args;
  va_start(args, fmt);
  va_list copy;
  va_copy(copy, args);
  const int n = std::vsnprintf(nullptr, 0, fmt, copy);
  va_end(copy);
  std::string out(n > 0 ? static_cast<size_t>(n) : 0, '\0');
  if (n > 0) std::vsnprintf(out.data(), out.size() + 1, fmt, args);
  va_end(args);
  return out;
}

}  // namespace sinew::cli
