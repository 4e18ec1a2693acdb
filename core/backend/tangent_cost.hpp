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
};

}  // namespace vti::backend
