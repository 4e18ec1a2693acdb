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
  residuals_.push_back({cost, loss, blocks, dynamic_cast<const TangentJacobianCost*>(cost)});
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
  // 1x1 (every inverse depth): the eigen-decomposition's own result, without its set-up.
  if (A.size() == 1) return Eigen::MatrixXd::Constant(1, 1, A(0, 0) > eps ? 1.0 / A(0, 0) : 0.0);
  Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> es(0.5 * (A + A.transpose()));
  const Eigen::VectorXd s = es.eigenvalues();
  Eigen::VectorXd inv(s.size());
  for (int i = 0; i < s.size(); ++i) inv[i] = s[i] > eps ? 1.0 / s[i] : 0.0;
  return es.eigenvectors() * inv.asDiagonal() * es.eigenvectors().transpose();
}
/// H(idx, idx) += sign M and g(idx) += sign v, the lower triangle of H only (idx: the rows and
/// columns of M in H).
void scatter_lower(const std::vector<int>& idx, const Eigen::MatrixXd& M, const Eigen::VectorXd& v, double sign,
                   Eigen::MatrixXd* H, Eigen::VectorXd* g) {
  for (size_t i = 0; i < idx.size(); ++i) {
    (*g)[idx[i]] += sign * v[static_cast<int>(i)];
    for (size_t j = 0; j < idx.size(); ++j)
      if (idx[j] <= idx[i]) (*H)(idx[i], idx[j]) += sign * M(static_cast<int>(i), static_cast<int>(j));
  }
}
}  // namespace

double MarginalizationInfo::point_information(const double* block) const {
  const auto it = point_information_.find(block);
  return it == point_information_.end() ? 0.0 : it->second;
}

bool MarginalizationInfo::marginalize(const std::vector<double*>& drop) {
  point_information_.clear();
  // Every block the residuals touch, numbered in order of first appearance.
  std::unordered_map<double*, int> index;
  std::vector<double*> ptr;
  std::vector<int> tangent, ambient;
  std::vector<const ceres::Manifold*> manifold;
  std::vector<char> pose_manifold;
  std::vector<std::vector<int>> res_blocks(residuals_.size());
  for (size_t i = 0; i < residuals_.size(); ++i)
    for (double* b : residuals_[i].blocks) {
      const auto [it, fresh] = index.emplace(b, static_cast<int>(ptr.size()));
      if (fresh) {
        ptr.push_back(b);
        auto m = manifolds_.find(b);
        manifold.push_back(m == manifolds_.end() ? nullptr : m->second);
        pose_manifold.push_back(dynamic_cast<const PoseManifold*>(manifold.back()) != nullptr);
        ambient.push_back(ambient_size(b));
        tangent.push_back(manifold.back() ? manifold.back()->TangentSize() : ambient.back());
      }
      res_blocks[i].push_back(it->second);
    }
  const int nb = static_cast<int>(ptr.size());
  std::vector<char> is_dropped(nb, 0);
  std::vector<int> dropped;
  for (double* d : drop) {
    auto it = index.find(d);
    if (it != index.end() && !is_dropped[it->second]) {
      is_dropped[it->second] = 1;
      dropped.push_back(it->second);
    }
  }
  // Dropped blocks that share no residual with each other (typically the points hosted by the
  // dropped keyframe) have a block-diagonal H among themselves and are eliminated one by one
  // (stage 1) from sparse couplings; the rest of the dropped blocks (the keyframe states) are
  // eliminated densely (stage 2). Sequential elimination equals the joint Schur complement, and
  // H is never formed over the points: only over the keyframe states, dropped and kept.
  std::stable_sort(dropped.begin(), dropped.end(), [&](int a, int b) { return tangent[a] < tangent[b]; });
  std::vector<std::vector<int>> coupled(nb);  // dropped-dropped adjacency
  for (const auto& rb : res_blocks)
    for (int a : rb)
      if (is_dropped[a])
        for (int b : rb)
          if (b != a && is_dropped[b]) coupled[a].push_back(b);
  constexpr int kNone = -1;
  std::vector<int> stage1_of(nb, kNone);  // position among the stage-1 blocks
  std::vector<int> stage1, stage2;
  for (int d : dropped) {
    const bool free = std::none_of(coupled[d].begin(), coupled[d].end(), [&](int c) { return stage1_of[c] != kNone; });
    if (free) {
      stage1_of[d] = static_cast<int>(stage1.size());
      stage1.push_back(d);
    } else {
      stage2.push_back(d);
    }
  }
  // Dense offsets: the stage-2 blocks, then the kept blocks in order of first appearance.
  std::vector<int> dense_offset(nb, kNone);
  int m2 = 0;
  for (int d : stage2) {
    dense_offset[d] = m2;
    m2 += tangent[d];
  }
  kept_.clear();
  kept_tangent_offset_.clear();
  int n = 0;
  for (const auto& rb : res_blocks)
    for (int b : rb)
      if (!is_dropped[b] && dense_offset[b] == kNone) {
        dense_offset[b] = m2 + n;
        kept_.push_back(ptr[b]);
        kept_tangent_offset_.push_back(n);
        n += tangent[b];
      }
  if (n == 0) return false;

  // Each block's PlusJacobian once (the same at every residual); empty for Euclidean blocks.
  std::vector<RowMat> plus(nb);
  for (int b = 0; b < nb; ++b)
    if (manifold[b]) plus[b] = plus_jacobian(manifold[b], ptr[b], ambient[b]);

  // A stage-1 block's own H and g, and its coupling W = J_dense^T J_own to each dense block.
  struct Stage1 {
    Eigen::MatrixXd H;
    Eigen::VectorXd g;
    std::vector<std::pair<int, Eigen::MatrixXd>> W;  // (dense block, tangent(dense) x tangent(own))
  };
  std::vector<Stage1> s1(stage1.size());
  for (size_t k = 0; k < stage1.size(); ++k) {
    s1[k].H.setZero(tangent[stage1[k]], tangent[stage1[k]]);
    s1[k].g.setZero(tangent[stage1[k]]);
  }
  auto coupling = [](Stage1& s, int block, int rows, int cols) -> Eigen::MatrixXd& {
    for (auto& [b, W] : s.W)
      if (b == block) return W;
    s.W.emplace_back(block, Eigen::MatrixXd::Zero(rows, cols));
    return s.W.back().second;
  };

  const int D = m2 + n;
  Eigen::MatrixXd H = Eigen::MatrixXd::Zero(D, D);  // lower triangle accumulated
  Eigen::VectorXd g = Eigen::VectorXd::Zero(D);
  cost_lin_ = 0;
  std::vector<RowMat> J_amb, J_tan;
  std::vector<double*> jac_ptrs;
  Eigen::VectorXd r, Jtr;
  Eigen::MatrixXd Jd, JtJ, Wd;
  std::vector<int> cols;
  for (size_t i = 0; i < residuals_.size(); ++i) {
    const auto& res = residuals_[i];
    const auto& rb = res_blocks[i];
    const int nr = res.cost->num_residuals();
    const auto& sizes = res.cost->parameter_block_sizes();
    const size_t nk = rb.size();
    r.resize(nr);
    if (J_amb.size() < nk) {
      J_amb.resize(nk);
      J_tan.resize(nk);
    }
    jac_ptrs.resize(nk);
    // Our own costs give pose Jacobians in the PoseManifold's tangent directly (as the window's
    // solver asks for them); other costs and manifolds go through ambient x PlusJacobian.
    const bool tangent_face =
        res.tangent && std::all_of(rb.begin(), rb.end(), [&](int b) { return !manifold[b] || pose_manifold[b]; });
    for (size_t k = 0; k < nk; ++k) {
      RowMat& J = tangent_face ? J_tan[k] : J_amb[k];
      J.resize(nr, tangent_face ? tangent[rb[k]] : sizes[k]);
      jac_ptrs[k] = J.data();
    }
    const bool ok = tangent_face ? res.tangent->EvaluateTangent(res.blocks.data(), r.data(), jac_ptrs.data())
                                 : res.cost->Evaluate(res.blocks.data(), r.data(), jac_ptrs.data());
    if (!ok) throw Error("marginalisation: a residual block failed to evaluate at the linearisation point");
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
    int own = kNone;  // this residual's stage-1 block (at most one, by the split above)
    for (size_t k = 0; k < nk; ++k) {
      if (tangent_face) {
        if (scale != 1.0) J_tan[k] *= scale;
      } else if (manifold[rb[k]]) {
        J_tan[k].noalias() = scale * J_amb[k] * plus[rb[k]];
      } else {
        J_tan[k] = scale * J_amb[k];
      }
      if (stage1_of[rb[k]] != kNone) own = static_cast<int>(k);
    }
    // The dense blocks' columns side by side: one J^T J per residual, scattered into H.
    int Ld = 0;
    for (size_t k = 0; k < nk; ++k)
      if (static_cast<int>(k) != own) Ld += tangent[rb[k]];
    Jd.resize(nr, Ld);
    cols.clear();
    for (size_t k = 0; k < nk; ++k) {
      if (static_cast<int>(k) == own) continue;
      Jd.middleCols(static_cast<int>(cols.size()), tangent[rb[k]]) = J_tan[k];
      for (int c = 0; c < tangent[rb[k]]; ++c) cols.push_back(dense_offset[rb[k]] + c);
    }
    JtJ.noalias() = Jd.transpose() * Jd;
    Jtr.noalias() = Jd.transpose() * r;
    scatter_lower(cols, JtJ, Jtr, 1.0, &H, &g);
    if (own != kNone) {
      Stage1& s = s1[stage1_of[rb[own]]];
      const RowMat& Js = J_tan[own];
      s.H.noalias() += Js.transpose() * Js;
      s.g.noalias() += Js.transpose() * r;
      Wd.noalias() = Jd.transpose() * Js;
      int row = 0;
      for (size_t k = 0; k < nk; ++k) {
        if (static_cast<int>(k) == own) continue;
        const int tb = tangent[rb[k]];
        coupling(s, rb[k], tb, static_cast<int>(Js.cols())) += Wd.middleRows(row, tb);
        row += tb;
      }
    }
  }

  // Stage 1: H -= W H_ss^+ W^T over each block's couplings (lower triangle), g -= W H_ss^+ g_s,
  // with the couplings gathered into one matrix so that the update is one product and a scatter.
  std::vector<int> rows;
  Eigen::MatrixXd W;
  for (Stage1& s : s1) {
    const int t = static_cast<int>(s.H.rows());
    const Eigen::MatrixXd inv = symmetric_pinv(s.H, opt_.eigen_threshold);
    int L = 0;
    for (const auto& c : s.W) L += static_cast<int>(c.second.rows());
    rows.clear();
    W.resize(L, t);
    for (const auto& [b, Wb] : s.W) {
      W.middleRows(static_cast<int>(rows.size()), Wb.rows()) = Wb;
      for (int k = 0; k < Wb.rows(); ++k) rows.push_back(dense_offset[b] + k);
    }
    const Eigen::MatrixXd K = W * inv;
    scatter_lower(rows, K * W.transpose(), K * s.g, -1.0, &H, &g);
  }
  for (size_t k = 0; k < s1.size(); ++k)
    if (s1[k].H.rows() == 1) point_information_[ptr[stage1[k]]] = s1[k].H(0, 0);
  H.triangularView<Eigen::StrictlyUpper>() = H.transpose();
  // Stage 2: dense elimination of the remaining dropped blocks.
  if (m2 > 0) {
    const Eigen::MatrixXd Hdd_inv = symmetric_pinv(H.topLeftCorner(m2, m2), opt_.eigen_threshold);
    const Eigen::MatrixXd Hkd = H.bottomLeftCorner(n, m2);
    H_star_ = H.bottomRightCorner(n, n) - Hkd * Hdd_inv * Hkd.transpose();
    b_star_ = g.tail(n) - Hkd * Hdd_inv * g.head(m2);
  } else {
    H_star_ = H;
    b_star_ = g;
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
    const double sv = S[keep[k]];
    J_lin_.row(static_cast<int>(k)) = std::sqrt(sv) * v.transpose();
    r_lin_[static_cast<int>(k)] = v.dot(b_star_) / std::sqrt(sv);
  }

  x_lin_.clear();
  kept_manifolds_.clear();
  for (double* b : kept_) {
    const int id = index.at(b);
    x_lin_.emplace_back(b, b + ambient[id]);
    kept_manifolds_.push_back(manifold[id]);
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
