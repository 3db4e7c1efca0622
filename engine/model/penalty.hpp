#pragma once
// The smooth one-sided quadratic Q of the paper (its reference [1]): zero for
// x <= 0, a cubic blend on [0, delta] and a quadratic of stiffness k beyond,
// so Q is C2 and convex. Used for cables (Eq. 2-3), ground contact and the
// slack-eating regularizer (Eq. 13).
//   Q(x) = k x^3 / (6 delta)                 0 <= x <= delta
//   Q(x) = k/2 (x^2 - delta x + delta^2/3)   x > delta
namespace sinew {

struct OneSidedQuadratic {
  double stiffness = 1.0;  // k, the second derivative once fully engaged
  double delta = 1e-3;     // width of the cubic blend (same unit as x)

  double value(double x) const {
    if (x <= 0) return 0;
    if (x <= delta) return stiffness * x * x * x / (6 * delta);
    return 0.5 * stiffness * (x * x - delta * x + delta * delta / 3);
  }
  double first(double x) const {
    if (x <= 0) return 0;
    if (x <= delta) return stiffness * x * x / (2 * delta);
    return stiffness * (x - 0.5 * delta);
  }
  double second(double x) const {
    if (x <= 0) return 0;
    if (x <= delta) return stiffness * x / delta;
    return stiffness;
  }
};

}  // namespace sinew
