#include "spec/motor_defaults.hpp"

#include <algorithm>
#include <cmath>

namespace sinew {

ContractionBounds contraction_bounds_for_cable(double cable_length) {
  const double L = std::max(0.0, cable_length);
  const auto round = [](double v) { return std::round(v * 1e4) / 1e4; };  // 0.1 mm
  ContractionBounds b;
  b.max = std::max(1e-4, round(0.5 * L));
  b.min = round(-0.1 * L);
  return b;
}

}  // namespace sinew
