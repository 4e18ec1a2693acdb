#pragma once
// Weak prior on one (a, b) affine brightness block: r = ((a - a0) / sigma_a, (b - b0) / sigma_b).
// Fixes the brightness gauge (only differences of a, b between frames are observable).
#include <ceres/sized_cost_function.h>

namespace vti::photometric {

class AffinePriorCost : public ceres::SizedCostFunction<2, 2> {
 public:
  AffinePriorCost(double a0, double b0, double sigma_a, double sigma_b)
      : a0_(a0), b0_(b0), wa_(1.0 / sigma_a), wb_(1.0 / sigma_b) {}
  bool Evaluate(double const* const* p, double* r, double** J) const override {
    r[0] = wa_ * (p[0][0] - a0_);
    r[1] = wb_ * (p[0][1] - b0_);
    if (J && J[0]) {
      J[0][0] = wa_;
      J[0][1] = 0;
      J[0][2] = 0;
      J[0][3] = wb_;
    }
    return true;
  }

 private:
  double a0_, b0_, wa_, wb_;
};

}  // namespace vti::photometric
