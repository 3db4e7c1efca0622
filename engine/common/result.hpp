#pragma once
// Errors as values at the engine's boundary: every operation a user's input can
// make fail (files, meshes, settings) returns Result<T>; broken invariants are asserts.
#include <optional>
#include <string>
#include <utility>
#include <variant>

namespace sinew {

// what kind of failure, so callers (CLI exit codes, editor messages) can react
enum class ErrorCode {
  kInvalidInput,   // a file or setting the user supplied is wrong (exit code 2)
  kIo,             // a file could not be read or written
  kMeshing,        // TetGen or mesh validation failed
  kSolver,         // a simulation or factorization failed
  kCancelled,      // the user asked to stop
  kInternal,       // a bug: should never happen
};

struct Error {
  ErrorCode code = ErrorCode::kInternal;
  std::string message;  // what went wrong, where, and what to try

  static Error invalid(std::string m) { return {ErrorCode::kInvalidInput, std::move(m)}; }
  static Error io(std::string m) { return {ErrorCode::kIo, std::move(m)}; }
  static Error meshing(std::string m) { return {ErrorCode::kMeshing, std::move(m)}; }
  static Error solver(std::string m) { return {ErrorCode::kSolver, std::move(m)}; }
};

// a value or an error; never both, never neither
template <class T>
class [[nodiscard]] Result {
 public:
  Result(T value) : v_(std::move(value)) {}
  Result(Error error) : v_(std::move(error)) {}

  bool ok() const { return v_.index() == 0; }
  explicit operator bool() const { return ok(); }

  T& value() & { return std::get<0>(v_); }
  const T& value() const& { return std::get<0>(v_); }
  T&& value() && { return std::get<0>(std::move(v_)); }
  T* operator->() { return &value(); }
  const T* operator->() const { return &value(); }
  T& operator*() & { return value(); }
  const T& operator*() const& { return value(); }

  const Error& error() const { return std::get<1>(v_); }

 private:
  std::variant<T, Error> v_;
};

// for operations that produce nothing but can fail
struct Ok {};
using Status = Result<Ok>;
inline Status ok_status() { return Ok{}; }

}  // namespace sinew
