#pragma once
// Optional second face of a ceres::CostFunction whose pose Jacobians are naturally tangent
// (right perturbation, backend/parameter_blocks.hpp): the window's solver asks for them directly
// and skips the lift to the ambient 7-vector and Ceres' multiplication back by PlusJacobian.
// Header-only so that cost-function libraries need no link dependency on the solver.
namespace vti::backend {

class TangentJacobianCost {
 public:
  virtual ~TangentJacobianCost() = default;
  /// Like ceres::CostFunction::Evaluate, but jacobians[i] (when non-null) is rows x tangent size
  /// of block i (row-major), i.e. already multiplied by the block's PlusJacobian.
  virtual bool EvaluateTangent(double const* const* parameters, double* residuals, double** jacobians) const = 0;
  /// A hint, issued a few residuals ahead of this one's evaluation: start loading the memory the
  /// evaluation will read (an image patch). Must not change any result.
  virtual void Prefetch() const {}
  /// Bytes from the start of the most-derived object that an evaluation reads (its own data); the
  /// solver prefetches them a few residuals ahead. 0: nothing to prefetch.
  virtual int FootprintBytes() const { return 0; }
  /// Optional: parameter blocks 0 and 1 are poses (tangent size 6) that the residual depends on
  /// only through their relative pose, so that d r / d x_1 = (d r / d x_0) M for a 6x6 M of the
  /// two poses alone (the photometric residual: M = -Adj(T_0^-1 T_1)). The solver then asks for
  /// block 0's Jacobian only (jacobians[1] null) and sums the normal equations once per pose
  /// pair instead of once per residual, as DSO does with its relative-pose Hessians.
  virtual bool HasRelativePoseMap() const { return false; }
  /// Writes M (6x6, row-major) for poses x_0 and x_1.
  virtual void RelativePoseMap(const double* /*pose0*/, const double* /*pose1*/, double* /*M*/) const {}
};

}  // namespace vti::backend
