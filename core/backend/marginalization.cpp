#include "core/backend/marginalization.hpp"

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <unordered_set>

#include "core/backend/parameter_blocks.hpp"
#include "core/common/error.hpp"

namespace vti::backend {

using RowMat = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;

MarginalizationInfo::~MarginalizationInfo() = default;

void MarginalizationInfo::add_residual_block(const ceres::CostFunction* cost, const ceres::LossFunction* loss,
                                             const std::vector<double*>& blocks) {
  require(cost != nullptr, "marginalisation: null cost function");
  const auto& sizes = cost->parameter_block_sizes();
  require(sizes.size() == blocks.size(), "marginalisation: cost function has " + std::to_string(sizes.size()) +
                                             " parameter blocks, " + std::to_string(blocks.size()) + " given");
  for (size_t k = 0; k < blocks.size(); ++k) {
    auto it = sizes_.find(blocks[k]);
    require(it == sizes_.end() || it->second == sizes[k], "marginalisation: parameter block used with two sizes");
    sizes_[blocks[k]] = sizes[k];
  }
  residuals_.push_back({cost, loss, blocks});
}

void MarginalizationInfo::set_manifold(double* block, const ceres::Manifold* manifold) { manifolds_[block] = manifold; }

void MarginalizationInfo::add_from_problem(const ceres::Problem& problem, const std::vector<double*>& drop) {
  std::unordered_set<ceres::ResidualBlockId> seen;
  for (double* d : drop) {
    std::vector<ceres::ResidualBlockId> ids;
    problem.GetResidualBlocksForParameterBlock(d, &ids);
    for (auto id : ids) {
      if (!seen.insert(id).second) continue;
      std::vector<double*> blocks;
      problem.GetParameterBlocksForResidualBlock(id, &blocks);
      for (double* b : blocks)
        if (!manifolds_.count(b)) set_manifold(b, problem.GetManifold(b));
      add_residual_block(problem.GetCostFunctionForResidualBlock(id), problem.GetLossFunctionForResidualBlock(id),
                         blocks);
    }
  }
}

void MarginalizationInfo::add_from_problem(const SchurLmProblem& problem, const std::vector<double*>& drop) {
  const std::unordered_set<const double*> dropped(drop.begin(), drop.end());
  for (const FactorBlock& f : problem.residuals()) {
    if (std::none_of(f.blocks.begin(), f.blocks.end(), [&](double* b) { return dropped.count(b) > 0; })) continue;
    for (double* b : f.blocks)
      if (!manifolds_.count(b)) set_manifold(b, problem.manifold(b));
    add_residual_block(f.cost, f.loss, f.blocks);
  }
}

int MarginalizationInfo::ambient_size(double* block) const { return sizes_.at(block); }

int MarginalizationInfo::tangent_size(double* block) const {
  auto it = manifolds_.find(block);
  if (it != manifolds_.end() && it->second) return it->second->TangentSize();
  return ambient_size(block);
}

namespace {
/// PlusJacobian (ambient x tangent) of a block, identity for Euclidean blocks.
RowMat plus_jacobian(const ceres::Manifold* m, const double* x, int ambient) {
  if (!m) return RowMat::Identity(ambient, ambient);
  RowMat J(m->AmbientSize(), m->TangentSize());
  m->PlusJacobian(x, J.data());
  return J;
}

/// Pseudo-inverse of a symmetric matrix, zeroing eigenvalues under eps (rank-deficient gauges).
Eigen::MatrixXd symmetric_pinv(const Eigen::MatrixXd& A, double eps) {
  Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> es(0.5 * (A + A.transpose()));
  const Eigen::VectorXd s = es.eigenvalues();
  Eigen::VectorXd inv(s.size());
  for (int i = 0; i < s.size(); ++i) inv[i] = s[i] > eps ? 1.0 / s[i] : 0.0;
  return es.eigenvectors() * inv.asDiagonal() * es.eigenvectors().transpose();
}
}  // namespace

bool MarginalizationInfo::marginalize(const std::vector<double*>& drop) {
  const std::unordered_set<double*> drop_set(drop.begin(), drop.end());
  // Dropped blocks that share no residual with each other (typically the points hosted by the
  // dropped keyframe) have a block-diagonal H among themselves and are eliminated one by one
  // (stage 1); the rest of the dropped blocks (the keyframe states) are eliminated densely
  // (stage 2). Sequential elimination equals the joint Schur complement, at a fraction of the
  // cost of a dense pseudo-inverse over hundreds of points.
  std::vector<double*> dropped;
  for (double* d : drop)
    if (sizes_.count(d) && std::find(dropped.begin(), dropped.end(), d) == dropped.end()) dropped.push_back(d);
  std::stable_sort(dropped.begin(), dropped.end(),
                   [&](double* a, double* b) { return tangent_size(a) < tangent_size(b); });
  std::unordered_map<double*, std::unordered_set<double*>> coupled;  // dropped-dropped adjacency
  for (const auto& res : residuals_)
    for (double* a : res.blocks)
      if (drop_set.count(a))
        for (double* b : res.blocks)
          if (b != a && drop_set.count(b)) coupled[a].insert(b);
  std::vector<double*> stage1, stage2;
  std::unordered_set<double*> in_stage1;
  for (double* d : dropped) {
    bool free = true;
    for (double* c : coupled[d])
      if (in_stage1.count(c)) free = false;
    if (free) {
      stage1.push_back(d);
      in_stage1.insert(d);
    } else {
      stage2.push_back(d);
    }
  }
  std::unordered_map<double*, int> offset;
  int m = 0, m1 = 0;
  std::vector<std::pair<int, int>> stage1_blocks;  // (offset, size)
  for (double* d : stage1) {
    offset[d] = m;
    stage1_blocks.emplace_back(m, tangent_size(d));
    m += tangent_size(d);
  }
  m1 = m;
  for (double* d : stage2) {
    offset[d] = m;
    m += tangent_size(d);
  }
  kept_.clear();
  kept_tangent_offset_.clear();
  int n = 0;
  for (const auto& res : residuals_)
    for (double* b : res.blocks)
      if (!drop_set.count(b) && !offset.count(b)) {
        offset[b] = m + n;
        kept_.push_back(b);
        kept_tangent_offset_.push_back(n);
        n += tangent_size(b);
      }
  if (n == 0) return false;

  const int N = m + n;
  Eigen::MatrixXd H = Eigen::MatrixXd::Zero(N, N);
  Eigen::VectorXd g = Eigen::VectorXd::Zero(N);
  cost_lin_ = 0;
  for (const auto& res : residuals_) {
    const int nr = res.cost->num_residuals();
    const auto& sizes = res.cost->parameter_block_sizes();
    Eigen::VectorXd r(nr);
    std::vector<RowMat> J_amb(res.blocks.size());
    std::vector<double*> jac_ptrs(res.blocks.size());
    for (size_t k = 0; k < res.blocks.size(); ++k) {
      J_amb[k].resize(nr, sizes[k]);
      jac_ptrs[k] = J_amb[k].data();
    }
    std::vector<const double*> params(res.blocks.begin(), res.blocks.end());
    if (!res.cost->Evaluate(params.data(), r.data(), jac_ptrs.data()))
      throw Error("marginalisation: a residual block failed to evaluate at the linearisation point");
    const double sq = r.squaredNorm();
    cost_lin_ += sq;
    // Robust loss: scale residual and Jacobian by sqrt(rho'(s)) (Ceres' first-order model
    // without the second-order Triggs correction, as in VINS-Mono).
    double scale = 1.0;
    if (res.loss) {
      double rho[3];
      res.loss->Evaluate(sq, rho);
      scale = std::sqrt(std::max(rho[1], 0.0));
    }
    r *= scale;
    std::vector<Eigen::MatrixXd> J_tan(res.blocks.size());
    for (size_t k = 0; k < res.blocks.size(); ++k) {
      auto it = manifolds_.find(res.blocks[k]);
      const ceres::Manifold* man = it == manifolds_.end() ? nullptr : it->second;
      J_tan[k] = scale * J_amb[k] * plus_jacobian(man, res.blocks[k], sizes[k]);
    }
    for (size_t a = 0; a < res.blocks.size(); ++a) {
      const int oa = offset.at(res.blocks[a]);
      const int na = static_cast<int>(J_tan[a].cols());
      g.segment(oa, na) += J_tan[a].transpose() * r;
      for (size_t b = 0; b < res.blocks.size(); ++b) {
        const int ob = offset.at(res.blocks[b]);
        H.block(oa, ob, na, J_tan[b].cols()) += J_tan[a].transpose() * J_tan[b];
      }
    }
  }

  // Stage 1: eliminate the mutually independent dropped blocks one at a time into the rest.
  const int nr = N - m1;
  Eigen::MatrixXd R = H.bottomRightCorner(nr, nr);
  Eigen::VectorXd gR = g.tail(nr);
  for (const auto& [o, t] : stage1_blocks) {
    const Eigen::MatrixXd inv = symmetric_pinv(H.block(o, o, t, t), opt_.eigen_threshold);
    const Eigen::MatrixXd Hrs = H.block(m1, o, nr, t);
    // Rows of Hrs are zero outside the blocks this one shares residuals with; skip them.
    std::vector<int> nz;
    for (int i = 0; i < nr; ++i)
      if (Hrs.row(i).squaredNorm() > 0) nz.push_back(i);
    const Eigen::MatrixXd K = Hrs * inv;  // nr x t
    for (int a : nz) {
      gR[a] -= K.row(a).dot(g.segment(o, t));
      for (int b : nz) R(a, b) -= K.row(a).dot(Hrs.row(b));
    }
  }
  // Stage 2: dense elimination of the remaining dropped blocks.
  const int m2 = m - m1;
  if (m2 > 0) {
    const Eigen::MatrixXd Hdd_inv = symmetric_pinv(R.topLeftCorner(m2, m2), opt_.eigen_threshold);
    const Eigen::MatrixXd Hkd = R.bottomLeftCorner(n, m2);
    H_star_ = R.bottomRightCorner(n, n) - Hkd * Hdd_inv * Hkd.transpose();
    b_star_ = gR.tail(n) - Hkd * Hdd_inv * gR.head(m2);
  } else {
    H_star_ = R;
    b_star_ = gR;
  }
  H_star_ = 0.5 * (H_star_ + H_star_.transpose());

  Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> es(H_star_);
  const Eigen::VectorXd S = es.eigenvalues();
  std::vector<int> keep;
  for (int i = 0; i < S.size(); ++i)
    if (S[i] > opt_.eigen_threshold) keep.push_back(i);
  J_lin_.resize(static_cast<int>(keep.size()), n);
  r_lin_.resize(static_cast<int>(keep.size()));
  for (size_t k = 0; k < keep.size(); ++k) {
    const Eigen::VectorXd v = es.eigenvectors().col(keep[k]);
    const double s = S[keep[k]];
    J_lin_.row(static_cast<int>(k)) = std::sqrt(s) * v.transpose();
    r_lin_[static_cast<int>(k)] = v.dot(b_star_) / std::sqrt(s);
  }

  x_lin_.clear();
  kept_manifolds_.clear();
  for (double* b : kept_) {
    x_lin_.emplace_back(b, b + ambient_size(b));
    auto it = manifolds_.find(b);
    kept_manifolds_.push_back(it == manifolds_.end() ? nullptr : it->second);
  }
  return !keep.empty();
}

MarginalizationFactor* MarginalizationInfo::make_factor() const {
  require(!kept_.empty() && J_lin_.rows() > 0, "marginalisation: make_factor() before a successful marginalize()");
  auto* f = new MarginalizationFactor();
  f->set_num_residuals(static_cast<int>(J_lin_.rows()));
  for (size_t k = 0; k < kept_.size(); ++k) {
    const int amb = static_cast<int>(x_lin_[k].size());
    f->mutable_parameter_block_sizes()->push_back(amb);
    f->ambient_size_.push_back(amb);
    f->tangent_offset_.push_back(kept_tangent_offset_[k]);
    const ceres::Manifold* man = kept_manifolds_[k];
    // Our own pose manifold is stateless: keep a private copy so the factor does not depend on
    // the lifetime of the Problem's manifold objects.
    if (man && dynamic_cast<const PoseManifold*>(man)) {
      f->owned_.push_back(std::make_shared<PoseManifold>());
      man = f->owned_.back().get();
    }
    f->manifolds_.push_back(man);
    f->tangent_size_.push_back(man ? man->TangentSize() : amb);
  }
  f->x_lin_ = x_lin_;
  f->J_lin_ = J_lin_;
  f->r_lin_ = r_lin_;
  return f;
}

bool MarginalizationFactor::Evaluate(double const* const* parameters, double* residuals, double** jacobians) const {
  const int nr = static_cast<int>(J_lin_.rows());
  const int n = static_cast<int>(J_lin_.cols());
  Eigen::VectorXd dx(n);
  for (size_t k = 0; k < x_lin_.size(); ++k) {
    const int o = tangent_offset_[k], t = tangent_size_[k];
    if (manifolds_[k]) {
      manifolds_[k]->Minus(parameters[k], x_lin_[k].data(), dx.data() + o);
    } else {
      for (int i = 0; i < t; ++i) dx[o + i] = parameters[k][i] - x_lin_[k][i];
    }
  }
  Eigen::Map<Eigen::VectorXd> r(residuals, nr);
  r = r_lin_ + J_lin_ * dx;
  if (!jacobians) return true;
  for (size_t k = 0; k < x_lin_.size(); ++k) {
    if (!jacobians[k]) continue;
    const int o = tangent_offset_[k], t = tangent_size_[k], amb = ambient_size_[k];
    Eigen::Map<RowMat> J(jacobians[k], nr, amb);
    if (manifolds_[k]) {
      // First-estimate Jacobian in the tangent space, mapped to ambient with MinusJacobian (the
      // left inverse of PlusJacobian), so Ceres' J * PlusJacobian gives back J_lin.
      RowMat Jm(t, amb);
      manifolds_[k]->MinusJacobian(parameters[k], Jm.data());
      J = J_lin_.middleCols(o, t) * Jm;
    } else {
      J = J_lin_.middleCols(o, t);
    }
  }
  return true;
}

}  // namespace vti::backend
