// libFuzzer target: the controls readers (CSV and JSON, the first byte picks) and the
// optimization result reader. Property: every accepted value is finite, and a
// result's arrays have the sizes they claim.
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <string>

#include "io/controls_io.hpp"
#include "io/result_io.hpp"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  if (size < 1) return 0;
  const std::string text(reinterpret_cast<const char*>(data + 1), size - 1);
  switch (data[0] % 3) {
    case 0:
    case 1: {
      auto c = data[0] % 3 == 0 ? sinew::parse_controls_csv(text, "fuzz.csv") : sinew::parse_controls_json(text, "fuzz.json");
      if (!c) {
        if (c.error().message.empty()) std::abort();
        return 0;
      }
      if (c->values.size() != c->motors.size()) std::abort();
      if (c->dt && !(std::isfinite(*c->dt) && *c->dt > 0)) std::abort();
      for (const auto& v : c->values)
        for (double x : v)
          if (!std::isfinite(x)) std::abort();
      // matching to a robot's motors holds the last value; it must not read past the end
      auto u = sinew::match_controls(*c, c->motors, c->dt.value_or(0.033), 8, "fuzz");
      if (u && !u->allFinite()) std::abort();
      break;
    }
    default: {
      auto r = sinew::parse_result_json(text, "fuzz.json");
      if (!r) {
        if (r.error().message.empty()) std::abort();
        return 0;
      }
      if (!r->controls.allFinite() || !r->controls_post.allFinite() || !r->z.allFinite() || !r->keyframes.allFinite())
        std::abort();
      if (static_cast<size_t>(r->controls.cols()) != r->motor_names.size()) std::abort();
      (void)sinew::result_controls_csv(*r);
      break;
    }
  }
  return 0;
}
