#pragma once
// Checks for a struct that lists its fields (common/field.hpp): every field that applies is
// set away from its default, and it survives a write and a strict read.
#include <gtest/gtest.h>

#include <algorithm>
#include <initializer_list>
#include <string>
#include <vector>

#include "common/json_archive.hpp"

namespace sinew::testing {

// the keys of the fields that apply to a struct, in list order
struct AppliedKeys {
  std::vector<std::string> keys;
  template <class T>
  void operator()(const Field& f, const T&) {
    if (f.applies) keys.emplace_back(f.key);
  }
};

// every field that applies to `s` is written, and differently from the default struct's;
// `unset`: keys the caller leaves out or at their default (one of two exclusive keys, a kind
// that is the default), each for a reason it gives
template <class S>
void expect_every_field_set(const S& s, std::initializer_list<const char*> unset = {}) {
  const Json j = write_fields(s), d = write_fields(S{});
  AppliedKeys k;
  visit_fields(k, s);
  for (const std::string& key : k.keys) {
    if (std::find(unset.begin(), unset.end(), key) != unset.end()) continue;
    EXPECT_TRUE(j.contains(key)) << key << " is not written";
    if (j.contains(key) && d.contains(key)) {
      EXPECT_NE(j[key], d[key]) << key << " is at its default";
    }
  }
}

// `s` written and read back strictly (through the text, as a file holds it) is `s`
template <class S>
void expect_round_trip(const S& s, std::initializer_list<const char*> unset = {}) {
  expect_every_field_set(s, unset);
  const std::string text = write_fields(s).dump(1);
  auto j = parse_json_text(text, "the text");
  ASSERT_TRUE(j.ok()) << j.error().message;
  auto back = read_fields(*j, "s", S{});
  ASSERT_TRUE(back.ok()) << back.error().message << "\n" << text;
  EXPECT_TRUE(*back == s) << text;
}

}  // namespace sinew::testing
