#pragma once
// for_each_leaf: every stored leaf of a struct that lists its fields (common/field.hpp), with
// its path as the robot file writes it. The editor's All fields panel, the generated
// reference and the generated tests walk it.
#include <map>
#include <string>
#include <type_traits>
#include <utility>
#include <vector>

#include "common/field.hpp"

namespace sinew {

std::string json_key_path(const std::string& path, const std::string& key);
std::string json_index_path(const std::string& path, size_t i);

template <class S>
concept Archived = std::is_class_v<S> && requires(S& s, FieldCounter& c) { visit_fields(c, s); };

// Calls fn(path, field, member) for every stored leaf of `s`: numbers, flags, strings,
// enums and arrays of those; it descends into nested structs, arrays of structs and maps of
// structs (paths "cables[0].stiffness", "gaits.walk.target.speed"). Only fields that apply
// are visited. For the editor's "all fields" view, the generated reference and the tests.
template <class S, class Fn>
void for_each_leaf(S& s, const std::string& path, Fn&& fn);

namespace archive_detail {
template <class T>
struct is_struct_vector : std::false_type {};
template <class T>
struct is_struct_vector<std::vector<T>> : std::bool_constant<Archived<T>> {};
template <class T>
struct is_struct_map : std::false_type {};
template <class T>
struct is_struct_map<std::map<std::string, T>> : std::bool_constant<Archived<T>> {};

template <class T, class Fn>
void leaf_value(T& v, const std::string& path, const Field& f, Fn& fn) {
  using U = std::remove_const_t<T>;
  if constexpr (Archived<U>) {
    for_each_leaf(v, path, fn);
  } else if constexpr (is_struct_vector<U>::value) {
    for (size_t i = 0; i < v.size(); ++i) for_each_leaf(v[i], json_index_path(path, i), fn);
  } else if constexpr (is_struct_map<U>::value) {
    for (auto& [k, x] : v) for_each_leaf(x, json_key_path(path, k), fn);
  } else {
    fn(path, f, v);
  }
}
template <class Fn>
class LeafVisitor {
 public:
  LeafVisitor(std::string path, Fn& fn) : path_(std::move(path)), fn_(fn) {}
  template <class T>
  void operator()(const Field& f, T& member) {
    if (f.applies) leaf_value(member, json_key_path(path_, f.key), f, fn_);
  }
  template <class G>
  void group(const Field& f, G&& g) {
    if (!f.applies) return;
    LeafVisitor sub(json_key_path(path_, f.key), fn_);
    g(sub);
  }

 private:
  std::string path_;
  Fn& fn_;
};
}  // namespace archive_detail

template <class S, class Fn>
void for_each_leaf(S& s, const std::string& path, Fn&& fn) {
  archive_detail::LeafVisitor<std::remove_reference_t<Fn>> v(path, fn);
  visit_fields(v, s);
}

}  // namespace sinew
