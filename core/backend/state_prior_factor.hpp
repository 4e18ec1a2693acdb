#pragma once
// Prior on one keyframe's pose, velocity and biases: fixes the gauge (position, yaw, and the
// observable roll/pitch weakly) and states the initial bias belief.
//   r = W * [ p - p0 (world),  Log(R0^T R),  v - v0,  bg - bg0,  ba - ba0 ]   (15)
// W is the 15x15 square-root information (upper triangular or diagonal; any W works).
// Parameters: pose (7), speedbias (9). PosePriorFactor is the 6-residual pose-only variant.
#include <ceres/sized_cost_function.h>

#include "core/backend/parameter_blocks.hpp"

namespace vti::backend {

using Mat15 = Eigen::Matrix<double, 15, 15>;

struct StatePriorSigmas {
  double position = 1e-3;      ///< m
  double yaw = 1e-3;           ///< rad (world z)
  double roll_pitch = 1e-2;    ///< rad
  double velocity = 0.1;       ///< m/s
  double gyro_bias = 1e-2;     ///< rad/s
  double accel_bias = 0.1;     ///< m/s^2
  template <class V>
  void visit(V& v) {
    v.field("position", position, "prior std on the first keyframe position [m]", 1e-9, 1e6);
    v.field("yaw", yaw, "prior std on the first keyframe yaw [rad]", 1e-9, 10.0);
    v.field("roll_pitch", roll_pitch, "prior std on roll/pitch [rad]", 1e-9, 10.0);
    v.field("velocity", velocity, "prior std on the velocity [m/s]", 1e-9, 1e6);
    v.field("gyro_bias", gyro_bias, "prior std on the gyro bias [rad/s]", 1e-9, 100.0);
    v.field("accel_bias", accel_bias, "prior std on the accel bias [m/s^2]", 1e-9, 100.0);
  }
};

/// Square-root information for the sigmas. Roll/pitch/yaw are taken about the world axes and
/// rotated into the body-frame rotation error of the residual.
Mat15 state_prior_sqrt_information(const StatePriorSigmas& s, const SE3& T_w_b0);

class StatePriorFactor : public ceres::SizedCostFunction<15, 7, 9> {
 public:
  StatePriorFactor(const SE3& T_w_b0, const Vec3& v_w0, const Vec3& bg0, const Vec3& ba0, const Mat15& sqrt_info);
  bool Evaluate(double const* const* parameters, double* residuals, double** jacobians) const override;

 private:
  SE3 T_w_b0_;
  Vec3 v0_, bg0_, ba0_;
  Mat15 sqrt_info_;
};

/// r = W * [ p - p0, Log(R0^T R) ] on one pose block.
class PosePriorFactor : public ceres::SizedCostFunction<6, 7> {
 public:
  PosePriorFactor(const SE3& T_w_b0, const Mat6& sqrt_info);
  bool Evaluate(double const* const* parameters, double* residuals, double** jacobians) const override;

 private:
  SE3 T_w_b0_;
  Mat6 sqrt_info_;
};

}  // namespace vti::backend
