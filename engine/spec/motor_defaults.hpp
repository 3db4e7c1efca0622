#pragma once
// A new motor's contraction bounds from the cable it pulls. A fixed default (-10..30 mm)
// suits the paper's 13 cm robots, whose cables are 52-60 mm long: the Tripod and the Puppy
// contract them by at most 30 mm (about half their length) and let out 5 mm (about a
// tenth). On a small design the same millimetres ask a 13 mm cable to shorten by 230%
// (alpha = alpha0 - u turns negative: no real cable does that, and the simulated leg is
// crushed flat), on a large one they barely move it. So a new motor gets the paper's
// ratios of its cable's rest length instead.
namespace sinew {

struct ContractionBounds {
  double min = 0, max = 0;  // [m], bounds on u
};

// -10% .. +50% of the cable's rest length [m], rounded to 0.1 mm (max at least 0.1 mm)
ContractionBounds contraction_bounds_for_cable(double cable_length);

}  // namespace sinew
