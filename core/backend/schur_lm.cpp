#include "core/backend/schur_lm.hpp"

#include "core/common/parallel.hpp"

#include <Eigen/Cholesky>
#include <Eigen/Core>
#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <map>
#include <stdexcept>
#include <unordered_map>

namespace vti::backend {

namespace {
// Ceres' line-search defaults: sufficient decrease, at most 20 contractions, smallest step.
constexpr double kArmijo = 1e-4;
constexpr int kMaxLineSearchSteps = 20;
constexpr double kMinLineSearchStep = 1e-9;
using Clock = std::chrono::steady_clock;
double seconds_since(Clock::time_point t0) { return std::chrono::duration<double>(Clock::now() - t0).count(); }
using RowMat = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;

// Ceres' Corrector: rescales r and J so that the Gauss-Newton model of 1/2 rho(|r|^2) matches
// the robustified cost to second order (Triggs et al.).
struct LossCorrection {
  double sqrt_rho1 = 1, residual_scaling = 1, alpha_sq_norm = 0;
};
LossCorrection loss_correction(const double rho[3], double sq_norm) {
  LossCorrection c;
  c.sqrt_rho1 = c.residual_scaling = std::sqrt(rho[1]);
  if (sq_norm > 0 && rho[2] > 0) {
    const double D = 1.0 + 2.0 * sq_norm * rho[2] / rho[1];
    const double alpha = 1.0 - std::sqrt(D);
    c.residual_scaling = c.sqrt_rho1 / (1 - alpha);
    c.alpha_sq_norm = alpha / sq_norm;
  }
  return c;
}
/// J <- sqrt(rho') (J - alpha/|r|^2 r r^T J), with r the uncorrected residual.
void correct_jacobian(const LossCorrection& c, const double* r, int rows, double* J, int cols) {
  if (c.alpha_sq_norm != 0) {
    Eigen::Map<RowMat> Jm(J, rows, cols);
    const Eigen::Map<const Eigen::VectorXd> rv(r, rows);
    const Eigen::RowVectorXd rtJ = rv.transpose() * Jm;
    Jm -= c.alpha_sq_norm * rv * rtJ;
  }
  // For a scaled loss (the window's photometric one) this scale is all; a plain loop, since the
  // dynamic-size Eigen map cost more than the product here.
  for (int i = 0; i < rows * cols; ++i) J[i] *= c.sqrt_rho1;
}

// out[c] += sum_k J[k][c] v[k] (J row-major rows x cols), summed over k in order: the same bits
// as the runtime-size loop, with the pattern's sizes unrolled.
template <int M, int T>
void add_Jt_v_fixed(const double* J, const double* v, double* out) {
  for (int c = 0; c < T; ++c) {
    double s = 0;
    for (int k = 0; k < M; ++k) s += J[k * T + c] * v[k];
    out[c] += s;
  }
}
void add_Jt_v(const double* J, int cols, const double* v, int rows, double* out) {
  if (rows == 8) {
    if (cols == 6) return add_Jt_v_fixed<8, 6>(J, v, out);
    if (cols == 2) return add_Jt_v_fixed<8, 2>(J, v, out);
  }
  for (int c = 0; c < cols; ++c) {
    double s = 0;
    for (int k = 0; k < rows; ++k) s += J[k * cols + c] * v[k];
    out[c] += s;
  }
}
// The same, accumulated term by term into out[c] (the point coupling's order).
template <int M, int T>
void add_Jt_v_inplace_fixed(const double* J, const double* v, double* out) {
  for (int c = 0; c < T; ++c)
    for (int k = 0; k < M; ++k) out[c] += J[k * T + c] * v[k];
}
void add_Jt_v_inplace(const double* J, int cols, const double* v, int rows, double* out) {
  if (rows == 8) {
    if (cols == 6) return add_Jt_v_inplace_fixed<8, 6>(J, v, out);
    if (cols == 2) return add_Jt_v_inplace_fixed<8, 2>(J, v, out);
  }
  for (int c = 0; c < cols; ++c)
    for (int k = 0; k < rows; ++k) out[c] += J[k * cols + c] * v[k];
}
}  // namespace

// What one Jacobian evaluation leaves for the step: the undamped frame system, and per point its
// diagonal, gradient and coupling to the frame blocks it touches.
struct SchurLmProblem::Linearisation {
  Eigen::MatrixXd H;  // frame x frame, lower triangle (sum of the parts, in order)
  Eigen::VectorXd g;
  std::vector<Eigen::MatrixXd> H_part;
  std::vector<Eigen::VectorXd> g_part;
  struct Point {
    double h = 0, g = 0;
    std::vector<int> blocks;   // frame block ids touched
    std::vector<double> w;     // coupling J_f^T J_p, per touched block (tangent-sized runs)
    std::vector<int> w_start;  // start of each block's run in w
  };
  std::vector<Point> points;
  std::vector<double> squared_norms;  // per residual, before the loss
  void reset(int F, int n_points, size_t parts, size_t residuals) {
    squared_norms.assign(residuals, 0.0);
    H_part.resize(parts);
    g_part.resize(parts);
    for (size_t k = 0; k < parts; ++k) {
      H_part[k].setZero(F, F);
      g_part[k].setZero(F);
    }
    points.resize(n_points);
    for (auto& p : points) {
      p.h = p.g = 0;
      p.blocks.clear();
      p.w.clear();
      p.w_start.clear();
    }
  }
};

void SchurLmProblem::add_frame_block(double* x, int size, const ceres::Manifold* manifold) {
  if (has_block(x)) return;
  index_.emplace(x, static_cast<int>(blocks_.size()));
  blocks_.push_back(Block{x, size, manifold ? manifold->TangentSize() : size, manifold, false, false, 0.0});
}

void SchurLmProblem::add_point_block(double* x, double lower_bound) {
  if (has_block(x)) return;
  index_.emplace(x, static_cast<int>(blocks_.size()));
  blocks_.push_back(Block{x, 1, 1, nullptr, true, false, lower_bound});
}

void SchurLmProblem::set_constant(double* x) {
  const int i = block_index(x);
  if (i < 0 || blocks_[i].point) throw std::invalid_argument("SchurLmProblem::set_constant: not a frame block");
  blocks_[i].constant = true;
}

int SchurLmProblem::block_index(const double* x) const {
  auto it = index_.find(x);
  return it == index_.end() ? -1 : it->second;
}

bool SchurLmProblem::has_block(const double* x) const { return block_index(x) >= 0; }
const ceres::Manifold* SchurLmProblem::manifold(const double* x) const {
  const int i = block_index(x);
  return i >= 0 ? blocks_[i].manifold : nullptr;
}

void SchurLmProblem::add_residual(const ceres::CostFunction* cost, const ceres::LossFunction* loss,
                                  const std::vector<double*>& blocks) {
  if (blocks.size() != cost->parameter_block_sizes().size())
    throw std::invalid_argument("SchurLmProblem::add_residual: parameter block count differs from the cost function's");
  std::vector<int> ids;
  int points = 0;
  for (size_t i = 0; i < blocks.size(); ++i) {
    const int id = block_index(blocks[i]);
    if (id < 0) throw std::invalid_argument("SchurLmProblem::add_residual: parameter block not added");
    if (blocks_[id].size != cost->parameter_block_sizes()[i])
      throw std::invalid_argument("SchurLmProblem::add_residual: parameter block size differs from the cost function's");
    points += blocks_[id].point;
    ids.push_back(id);
  }
  if (points > 1) throw std::invalid_argument("SchurLmProblem::add_residual: a residual may touch at most one point block");
  residuals_.push_back({cost, loss, blocks});
  residual_block_ids_.push_back(std::move(ids));
  const auto* tangent = dynamic_cast<const TangentJacobianCost*>(cost);
  tangent_costs_.push_back(tangent);
  // The pair path needs blocks 0 and 1 to be distinct 6-d frame blocks (poses).
  const std::vector<int>& rids = residual_block_ids_.back();
  relative_pose_.push_back(relative_pose_enabled_ && tangent && tangent->HasRelativePoseMap() && rids.size() >= 2 &&
                           rids[0] != rids[1] && !blocks_[rids[0]].point && !blocks_[rids[1]].point &&
                           blocks_[rids[0]].tangent == 6 && blocks_[rids[1]].tangent == 6);
  footprints_.push_back(tangent ? Footprint{static_cast<const char*>(dynamic_cast<const void*>(cost)), tangent->FootprintBytes()}
                                : Footprint{});
}

void SchurLmProblem::export_to(ceres::Problem* problem) const {
  // Ceres takes non-const pointers; with DO_NOT_TAKE_OWNERSHIP it never modifies or frees them.
  for (const Block& b : blocks_) {
    problem->AddParameterBlock(b.x, b.size, const_cast<ceres::Manifold*>(b.manifold));
    if (b.point) problem->SetParameterLowerBound(b.x, 0, b.lower_bound);
    if (b.constant) problem->SetParameterBlockConstant(b.x);
  }
  for (const FactorBlock& f : residuals_)
    problem->AddResidualBlock(const_cast<ceres::CostFunction*>(f.cost), const_cast<ceres::LossFunction*>(f.loss), f.blocks);
}

void SchurLmProblem::update_squared_norms() {
  squared_norms_.assign(residuals_.size(), 0.0);
  std::vector<double> r;
  for (size_t i = 0; i < residuals_.size(); ++i) {
    const FactorBlock& f = residuals_[i];
    const std::vector<const double*> params(f.blocks.begin(), f.blocks.end());
    r.assign(static_cast<size_t>(f.cost->num_residuals()), 0.0);
    f.cost->Evaluate(params.data(), r.data(), nullptr);
    for (double v : r) squared_norms_[i] += v * v;
  }
}

namespace {
template <int M, int TA, int TB>
void add_AtB_fixed(const double* A, const double* B, Eigen::MatrixXd& C, int ra, int cb) {
  using MA = Eigen::Matrix<double, M, TA, TA == 1 ? Eigen::ColMajor : Eigen::RowMajor>;
  using MB = Eigen::Matrix<double, M, TB, TB == 1 ? Eigen::ColMajor : Eigen::RowMajor>;
  C.block<TA, TB>(ra, cb).noalias() += Eigen::Map<const MA>(A).transpose() * Eigen::Map<const MB>(B);
}

// C's diagonal block at (ra, ra) += A^T A, lower triangle only: nothing reads a diagonal block's
// upper half (the Cholesky, the model's product and the Jacobi scaling all use the lower
// triangle), and that half is 15 of a 6x6 block's 36 entries.
template <int M, int T>
void add_AtA_lower_fixed(const double* A, Eigen::MatrixXd& C, int ra) {
  for (int c = 0; c < T; ++c)
    for (int r = c; r < T; ++r) {
      double s = 0;
      for (int k = 0; k < M; ++k) s += A[k * T + r] * A[k * T + c];
      C(ra + r, ra + c) += s;
    }
}
void add_AtA_lower(const double* A, int t, int m, Eigen::MatrixXd& C, int ra) {
  if (m == 8) {
    if (t == 6) return add_AtA_lower_fixed<8, 6>(A, C, ra);
    if (t == 2) return add_AtA_lower_fixed<8, 2>(A, C, ra);
  }
  for (int c = 0; c < t; ++c)
    for (int r = c; r < t; ++r) {
      double s = 0;
      for (int k = 0; k < m; ++k) s += A[k * t + r] * A[k * t + c];
      C(ra + r, ra + c) += s;
    }
}
// C (lower-left block of the frame system at rows ra, cols cb) += A^T B for row-major m x ta and
// m x tb Jacobians. The photometric pattern's sizes (8 rows; pose 6, affine 2) get fixed-size
// products; anything else plain loops.
void add_AtB(const double* A, int ta, const double* B, int tb, int m, Eigen::MatrixXd& C, int ra, int cb) {
  if (m == 8) {
    if (ta == 6 && tb == 6) return add_AtB_fixed<8, 6, 6>(A, B, C, ra, cb);
    if (ta == 6 && tb == 2) return add_AtB_fixed<8, 6, 2>(A, B, C, ra, cb);
    if (ta == 2 && tb == 6) return add_AtB_fixed<8, 2, 6>(A, B, C, ra, cb);
    if (ta == 2 && tb == 2) return add_AtB_fixed<8, 2, 2>(A, B, C, ra, cb);
  }
  for (int a = 0; a < ta; ++a)
    for (int b = 0; b < tb; ++b) {
      double s = 0;
      for (int k = 0; k < m; ++k) s += A[k * ta + a] * B[k * tb + b];
      C(ra + a, cb + b) += s;
    }
}
}  // namespace

namespace {
// The normal equations of the residuals of one part that share their blocks and whose blocks 0
// and 1 are a relative pose pair (TangentJacobianCost::HasRelativePoseMap): summed over the
// "reduced" blocks (every frame block but block 1), and expanded to the full blocks once per
// evaluation with J_1 = J_0 M. For the window: one (host, target, cameras) pair's points.
struct PairAccumulator {
  std::vector<int> ids;      // the residual's block ids, -1 for the point
  std::vector<int> reduced;  // parameter indices of the reduced frame blocks, in order
  std::vector<int> start;    // per parameter: offset in the reduced system (-1: not in it)
  int dim = 0;
  Eigen::MatrixXd G;  // reduced J^T J, lower triangle
  Eigen::VectorXd g;
  Eigen::Matrix<double, 6, 6, Eigen::RowMajor> M;
  bool active = false;
};
}  // namespace

bool SchurLmProblem::evaluate_part(size_t part_index, double* cost_out, Linearisation* lin,
                                   std::vector<double>* norms) const {
  const bool want_jacobians = lin != nullptr;
  const std::vector<int>& part = parts_[part_index];
  int max_rows = 0;
  for (int ri : part) max_rows = std::max(max_rows, residuals_[ri].cost->num_residuals());
  std::vector<double> res(max_rows);
  std::vector<const double*> params;
  std::vector<double*> jac_ptrs;
  std::vector<std::vector<double>> jac_amb, jac_tan;
  std::vector<double*> J;  // per parameter: rows x tangent (null when constant)
  std::vector<int> frame_params;
  double cost = 0;
  std::vector<PairAccumulator> pairs(want_jacobians ? part_pair_count_[part_index] : 0);
  // Adds a pair's sums to the part's frame system: H_full = E^T G E, g_full = E^T g with E the
  // identity on the reduced blocks plus M from block 0 into block 1.
  auto flush_pair = [&](PairAccumulator& pair) {
    if (!pair.active) return;
    pair.active = false;
    const size_t nb = pair.ids.size();
    std::vector<int> full_start(nb, -1);
    int full_dim = 0;
    for (size_t i = 0; i < nb; ++i) {
      if (pair.start[i] < 0 && i != 1) continue;
      full_start[i] = full_dim;
      full_dim += blocks_[pair.ids[i]].tangent;
    }
    Eigen::MatrixXd E = Eigen::MatrixXd::Zero(pair.dim, full_dim);
    for (int i : pair.reduced) {
      const int t = blocks_[pair.ids[i]].tangent;
      E.block(pair.start[i], full_start[i], t, t).setIdentity();
    }
    E.block<6, 6>(pair.start[0], full_start[1]) = pair.M;
    const Eigen::MatrixXd G = pair.G.selfadjointView<Eigen::Lower>();
    const Eigen::MatrixXd H_full = E.transpose() * G * E;
    const Eigen::VectorXd g_full = E.transpose() * pair.g;
    Eigen::MatrixXd& H = lin->H_part[part_index];
    Eigen::VectorXd& g = lin->g_part[part_index];
    for (size_t a = 0; a < nb; ++a) {
      if (full_start[a] < 0) continue;
      const Block& A = blocks_[pair.ids[a]];
      g.segment(A.offset, A.tangent) += g_full.segment(full_start[a], A.tangent);
      for (size_t b = 0; b < nb; ++b) {
        if (full_start[b] < 0) continue;
        const Block& B = blocks_[pair.ids[b]];
        if (B.offset > A.offset) continue;
        H.block(A.offset, B.offset, A.tangent, B.tangent) +=
            H_full.block(full_start[a], full_start[b], A.tangent, B.tangent);
      }
    }
  };
  // How many residuals ahead the next image reads are announced (TangentJacobianCost::Prefetch).
  // Two ahead is early enough for the rows to arrive and measured no worse than four
  // (docs/experiments.md); the prefetch changes no value.
  constexpr size_t kPrefetchAhead = 2;
  // The cost objects themselves are scattered on the heap: their own data is requested further
  // ahead, since the image prefetch (above) must read it.
  constexpr size_t kObjectPrefetchAhead = 6;
  for (size_t j = 0; j < part.size(); ++j) {
    const int ri = part[j];
    if (j + kObjectPrefetchAhead < part.size()) {
      const int rn = part[j + kObjectPrefetchAhead];
      const Footprint& fp = footprints_[rn];
      for (int b = 0; b < fp.bytes; b += 64) __builtin_prefetch(fp.start + b);
      __builtin_prefetch(residual_block_ids_[rn].data());
    }
    if (j + kPrefetchAhead < part.size())
      if (const TangentJacobianCost* ahead = tangent_costs_[part[j + kPrefetchAhead]]) ahead->Prefetch();
    const FactorBlock& f = residuals_[ri];
    const auto& ids = residual_block_ids_[ri];
    const TangentJacobianCost* tangent_cost = tangent_costs_[ri];
    const int m = f.cost->num_residuals();
    const size_t nb = ids.size();
    // Relative-pose path (pair_slot_ set by solve(): both poses free).
    const bool relative = want_jacobians && pair_slot_[ri] >= 0;
    params.resize(nb);
    jac_ptrs.assign(nb, nullptr);
    J.assign(nb, nullptr);
    if (jac_amb.size() < nb) {
      jac_amb.resize(nb);
      jac_tan.resize(nb);
    }
    for (size_t i = 0; i < nb; ++i) {
      const Block& b = blocks_[ids[i]];
      params[i] = b.x;
      if (!want_jacobians || b.constant || (relative && i == 1)) continue;
      jac_tan[i].resize(static_cast<size_t>(m) * b.tangent);
      J[i] = jac_tan[i].data();
      if (tangent_cost || !b.manifold) {
        jac_ptrs[i] = J[i];
      } else {
        jac_amb[i].resize(static_cast<size_t>(m) * b.size);
        jac_ptrs[i] = jac_amb[i].data();
      }
    }
    double** jp = want_jacobians ? jac_ptrs.data() : nullptr;
    const bool ok = tangent_cost ? tangent_cost->EvaluateTangent(params.data(), res.data(), jp)
                                 : f.cost->Evaluate(params.data(), res.data(), jp);
    if (!ok) return false;
    double sq = 0;
    for (int k = 0; k < m; ++k) sq += res[k] * res[k];
    double rho[3] = {sq, 1.0, 0.0};
    if (f.loss) f.loss->Evaluate(sq, rho);
    cost += 0.5 * rho[0];
    if (norms) (*norms)[ri] = sq;
    if (!want_jacobians) continue;
    int point_param = -1;
    for (size_t i = 0; i < nb; ++i) {
      const Block& b = blocks_[ids[i]];
      if (!J[i]) continue;
      if (!tangent_cost && b.manifold) b.manifold->RightMultiplyByPlusJacobian(b.x, m, jac_amb[i].data(), J[i]);
      if (b.point) point_param = static_cast<int>(i);
    }
    if (f.loss) {
      const LossCorrection c = loss_correction(rho, sq);
      for (size_t i = 0; i < nb; ++i)
        if (J[i]) correct_jacobian(c, res.data(), m, J[i], blocks_[ids[i]].tangent);
      for (int k = 0; k < m; ++k) res[k] *= c.residual_scaling;
    }
    // J^T r and the lower triangle of J^T J of the frame parameters `params`, into C and c at
    // offset_of(parameter): the pair accumulators' reduced system or the part's frame system.
    auto add_normal_equations = [&](const std::vector<int>& params, auto offset_of, Eigen::MatrixXd& C, double* c) {
      for (int a : params) {
        const int ta = blocks_[ids[a]].tangent, oa = offset_of(a);
        add_Jt_v(J[a], ta, res.data(), m, c + oa);
        for (int b : params) {
          const int ob = offset_of(b);
          if (ob > oa) continue;
          if (a == b)
            add_AtA_lower(J[a], ta, m, C, oa);
          else
            add_AtB(J[a], ta, J[b], blocks_[ids[b]].tangent, m, C, oa, ob);
        }
      }
    };
    PairAccumulator* pair_ptr = relative ? &pairs[pair_slot_[ri]] : nullptr;
    if (relative) {
      PairAccumulator& pair = *pair_ptr;
      if (!pair.active) {
        pair.ids.clear();
        for (size_t i = 0; i < nb; ++i) pair.ids.push_back(blocks_[ids[i]].point ? -1 : ids[i]);
        pair.reduced.clear();
        pair.start.assign(nb, -1);
        pair.dim = 0;
        for (size_t i = 0; i < nb; ++i) {
          if (!J[i] || blocks_[ids[i]].point) continue;
          pair.reduced.push_back(static_cast<int>(i));
          pair.start[i] = pair.dim;
          pair.dim += blocks_[ids[i]].tangent;
        }
        pair.G.setZero(pair.dim, pair.dim);
        pair.g.setZero(pair.dim);
        tangent_cost->RelativePoseMap(blocks_[ids[0]].x, blocks_[ids[1]].x, pair.M.data());
        pair.active = true;
      }
      add_normal_equations(pair.reduced, [&pair](int i) { return pair.start[i]; }, pair.G, pair.g.data());
    } else {
      frame_params.clear();
      for (size_t i = 0; i < nb; ++i)
        if (J[i] && !blocks_[ids[i]].point) frame_params.push_back(static_cast<int>(i));
      add_normal_equations(frame_params, [&](int i) { return blocks_[ids[i]].offset; }, lin->H_part[part_index],
                           lin->g_part[part_index].data());
    }
    if (point_param < 0) continue;
    auto& P = lin->points[blocks_[ids[point_param]].offset];
    const double* jpt = J[point_param];
    for (int k = 0; k < m; ++k) {
      P.h += jpt[k] * jpt[k];
      P.g += jpt[k] * res[k];
    }
    auto coupling = [&P](int id, int tangent) {
      size_t k = 0;
      while (k < P.blocks.size() && P.blocks[k] != id) ++k;
      if (k == P.blocks.size()) {
        P.blocks.push_back(id);
        P.w_start.push_back(static_cast<int>(P.w.size()));
        P.w.resize(P.w.size() + tangent, 0.0);
      }
      return P.w.data() + P.w_start[k];
    };
    for (size_t a = 0; a < nb; ++a) {
      const Block& A = blocks_[ids[a]];
      if (!J[a] || A.point) continue;
      if (relative && a == 0) {
        // J_1^T J_p = M^T (J_0^T J_p).
        double w0[6] = {0, 0, 0, 0, 0, 0};
        add_Jt_v_inplace(J[0], 6, jpt, m, w0);
        double* out0 = coupling(ids[0], 6);
        for (int r = 0; r < 6; ++r) out0[r] += w0[r];
        double* out1 = coupling(ids[1], 6);
        for (int c = 0; c < 6; ++c) {
          double v = 0;
          for (int r = 0; r < 6; ++r) v += pair_ptr->M(r, c) * w0[r];
          out1[c] += v;
        }
        continue;
      }
      add_Jt_v_inplace(J[a], A.tangent, jpt, m, coupling(ids[a], A.tangent));
    }
  }
  for (PairAccumulator& pair : pairs) flush_pair(pair);  // slot order: deterministic
  *cost_out = cost;
  return std::isfinite(cost);
}

bool SchurLmProblem::evaluate(double* cost_out, Linearisation* lin, std::vector<double>* norms) const {
  const size_t n = parts_.size();
  if (lin) {
    lin->reset(frame_dim_, n_points_, n, residuals_.size());
    norms = &lin->squared_norms;
  } else if (norms) {
    norms->assign(residuals_.size(), 0.0);
  }
  std::vector<double> costs(n, 0.0);
  std::vector<char> ok(n, 0);
  run_parts(static_cast<int>(n), [&](int k) { ok[k] = evaluate_part(static_cast<size_t>(k), &costs[k], lin, norms); });
  double cost = 0;
  for (size_t k = 0; k < n; ++k) {
    if (!ok[k]) return false;
    cost += costs[k];
  }
  if (lin) {
    lin->H = lin->H_part[0];
    lin->g = lin->g_part[0];
    for (size_t k = 1; k < n; ++k) {
      lin->H += lin->H_part[k];
      lin->g += lin->g_part[k];
    }
  }
  *cost_out = cost;
  return std::isfinite(cost);
}

SchurLmSummary SchurLmProblem::solve(const SchurLmOptions& o) {
  const auto t0 = Clock::now();
  const double clock_origin = o.clock_s ? o.clock_s() : 0.0;
  SchurLmSummary sum;
  // Offsets: free frame blocks in insertion order, points numbered.
  frame_dim_ = 0;
  n_points_ = 0;
  for (auto& b : blocks_) {
    if (b.point) {
      b.offset = n_points_++;
    } else if (!b.constant) {
      b.offset = frame_dim_;
      frame_dim_ += b.tangent;
    }
  }
  const int F = frame_dim_, n_points = n_points_;
  // Parts: residuals without a point go to part 0; points are split into contiguous ranges of
  // about equal residual counts, so each point's accumulators are written by one part only.
  {
    const int T = std::max(1, o.threads);
    std::vector<int> point_of(residuals_.size(), -1), per_point(n_points, 0);
    for (size_t ri = 0; ri < residuals_.size(); ++ri)
      for (int id : residual_block_ids_[ri])
        if (blocks_[id].point) point_of[ri] = blocks_[id].offset;
    for (int p : point_of)
      if (p >= 0) ++per_point[p];
    const long with_point = std::count_if(point_of.begin(), point_of.end(), [](int p) { return p >= 0; });
    std::vector<int> part_of_point(n_points, 0);
    long seen = 0;
    for (int j = 0; j < n_points; ++j) {
      part_of_point[j] = static_cast<int>(std::min<long>(T - 1, with_point > 0 ? seen * T / with_point : 0));
      seen += per_point[j];
    }
    parts_.assign(T, {});
    for (size_t ri = 0; ri < residuals_.size(); ++ri)
      parts_[point_of[ri] < 0 ? 0 : part_of_point[point_of[ri]]].push_back(static_cast<int>(ri));
    // Relative-pose residuals with both poses free share one accumulator per part and block
    // tuple (the point's place marked, so one slot has one parameter layout).
    pair_slot_.assign(residuals_.size(), -1);
    part_pair_count_.assign(T, 0);
    for (int k = 0; k < T; ++k) {
      std::map<std::vector<int>, int> slots;
      for (int ri : parts_[k]) {
        const auto& ids = residual_block_ids_[ri];
        if (!relative_pose_[ri] || blocks_[ids[0]].constant || blocks_[ids[1]].constant) continue;
        std::vector<int> key;
        for (int id : ids) key.push_back(blocks_[id].point ? -1 : id);
        pair_slot_[ri] = slots.emplace(std::move(key), static_cast<int>(slots.size())).first->second;
      }
      part_pair_count_[k] = static_cast<int>(slots.size());
    }
  }
  Eigen::VectorXd dx = Eigen::VectorXd::Zero(F), dp = Eigen::VectorXd::Zero(n_points);
  // Snapshot storage for rejected steps.
  std::vector<double> saved;
  auto save = [&] {
    saved.clear();
    for (const auto& b : blocks_) saved.insert(saved.end(), b.x, b.x + b.size);
  };
  auto restore = [&] {
    size_t k = 0;
    for (auto& b : blocks_) {
      std::copy(saved.begin() + static_cast<long>(k), saved.begin() + static_cast<long>(k + b.size), b.x);
      k += b.size;
    }
  };
  // x <- Plus(x, a * step), projected onto the bounds (from the saved state's values in place).
  std::vector<double> x_new, scaled;
  auto apply_step = [&](double a) {
    for (auto& b : blocks_) {
      if (b.constant) continue;
      if (b.point) {
        b.x[0] = std::max(b.x[0] + a * dp[b.offset], b.lower_bound);
      } else if (b.manifold) {
        x_new.resize(b.size);
        scaled.assign(dx.data() + b.offset, dx.data() + b.offset + b.tangent);
        for (double& v : scaled) v *= a;
        b.manifold->Plus(b.x, scaled.data(), x_new.data());
        std::copy(x_new.begin(), x_new.end(), b.x);
      } else {
        for (int k = 0; k < b.size; ++k) b.x[k] += a * dx[b.offset + k];
      }
    }
  };
  // The current linearisation and the candidate's: a step is normally evaluated with its
  // Jacobians, so an accepted step needs no second pass (see defer_candidate_jacobians below for
  // the candidates evaluated for their cost first).
  Linearisation lin, trial;
  std::vector<double> trial_norms;  // a candidate's |r_i|^2 when it was evaluated without Jacobians
  double cost = 0;
  {
    const auto tj = Clock::now();
    const bool ok = evaluate(&cost, &lin);
    sum.jacobian_time_s += seconds_since(tj);
    sum.initial_cost = sum.final_cost = cost;
    sum.iterations = 1;
    if (!ok) {
      sum.total_time_s = seconds_since(t0);
      return sum;
    }
  }
  sum.usable = true;
  sum.termination = SchurLmSummary::Termination::kNoConvergence;
  double radius = o.initial_trust_radius, decrease_factor = 2.0;
  std::vector<double> h_damped(n_points);
  // Ceres scales the columns by s = 1/(1 + sqrt(diag J^T J)), computed once from the first
  // Jacobian and kept for the whole solve (Jacobi scaling), and damps with the scaled diagonal
  // clamped to [1e-6, 1e32]; in unscaled terms that is clamp(d s^2) / s^2.
  std::vector<double> scale_frame(F), scale_point(n_points);
  for (int i = 0; i < F; ++i) scale_frame[i] = 1.0 / (1.0 + std::sqrt(lin.H(i, i)));
  for (int j = 0; j < n_points; ++j) scale_point[j] = 1.0 / (1.0 + std::sqrt(lin.points[j].h));
  auto damping = [](double d, double s) { return std::clamp(d * s * s, 1e-6, 1e32) / (s * s); };
  // The time cap is kept by forecast: with the longest iteration so far as the estimate, no
  // iteration starts that would end past the cap, and the one after which no other would fit is
  // the last (its candidate is evaluated for its cost alone, see defer_candidate_jacobians).
  double previous_start = -1, longest_iteration = 0;
  bool last_by_time = false;
  auto elapsed = [&] { return o.clock_s ? o.clock_s() - clock_origin : seconds_since(t0); };
  for (int it = 0; it < o.max_iterations; ++it) {
    const double start = elapsed();
    if (previous_start >= 0) longest_iteration = std::max(longest_iteration, start - previous_start);
    previous_start = start;
    if (last_by_time || start > o.max_time_s || (it > 0 && start + longest_iteration > o.max_time_s)) {
      sum.stopped_by_time = true;
      break;
    }
    last_by_time = it > 0 && start + 2 * longest_iteration > o.max_time_s;
    const auto tl = Clock::now();
    const double mu = 1.0 / radius;
    // The points' Schur complement, sum_j w_j w_j^T / h_j, in fixed point ranges on the
    // evaluation threads, subtracted in part order (deterministic for a given thread count).
    const int T = std::max(1, o.threads);
    std::vector<Eigen::MatrixXd> S_points(T);
    std::vector<Eigen::VectorXd> g_points(T);
    run_parts(T, [&](int k) {
      Eigen::MatrixXd& Sk = S_points[k];
      Eigen::VectorXd& gk = g_points[k];
      Sk.setZero(F, F);
      gk.setZero(F);
      const auto [first, last] = part_range(static_cast<size_t>(n_points), T, k);
      for (size_t j = first; j < last; ++j) {
        const auto& P = lin.points[j];
        h_damped[j] = P.h + mu * damping(P.h, scale_point[j]);
        const double inv = 1.0 / h_damped[j];
        for (size_t a = 0; a < P.blocks.size(); ++a) {
          const Block& A = blocks_[P.blocks[a]];
          const double* wa = P.w.data() + P.w_start[a];
          for (int r = 0; r < A.tangent; ++r) gk[A.offset + r] += wa[r] * P.g * inv;
          for (size_t b = 0; b < P.blocks.size(); ++b) {
            const Block& B = blocks_[P.blocks[b]];
            if (B.offset > A.offset) continue;
            const double* wb = P.w.data() + P.w_start[b];
            const bool diagonal = a == b;  // lower triangle only, as above
            for (int c = 0; c < B.tangent; ++c) {
              const double wbc = wb[c] * inv;
              for (int r = diagonal ? c : 0; r < A.tangent; ++r) Sk(A.offset + r, B.offset + c) += wa[r] * wbc;
            }
          }
        }
      }
    });
    Eigen::MatrixXd S = lin.H;
    Eigen::VectorXd gr = lin.g;
    for (int i = 0; i < F; ++i) S(i, i) += mu * damping(lin.H(i, i), scale_frame[i]);
    for (int k = 0; k < T; ++k) {
      S.triangularView<Eigen::Lower>() -= S_points[k];
      gr -= g_points[k];
    }
    bool step_valid = true;
    if (F > 0) {
      // Solved in the Jacobi-scaled variables, as Ceres does: the window's diagonal spans ~12
      // orders of magnitude (marginalisation prior against affine blocks), and Cholesky on the
      // unscaled system loses the digits that the scaled one keeps.
      const Eigen::Map<const Eigen::VectorXd> sc(scale_frame.data(), F);
      for (int c = 0; c < F; ++c)
        for (int r = c; r < F; ++r) S(r, c) *= sc[r] * sc[c];
      Eigen::LLT<Eigen::MatrixXd, Eigen::Lower> llt(S);
      if (llt.info() != Eigen::Success) step_valid = false;
      else dx = sc.asDiagonal() * llt.solve(-(sc.asDiagonal() * gr));
      if (!dx.allFinite()) step_valid = false;
    }
    double model_change = 0, directional_derivative = 0;
    if (step_valid) {
      // Points by back-substitution; the model change -(g^T d + 1/2 d^T H d) with undamped H.
      double quad = F > 0 ? dx.dot(lin.H.selfadjointView<Eigen::Lower>() * dx) : 0.0;
      double lin_term = F > 0 ? lin.g.dot(dx) : 0.0;
      for (int j = 0; j < n_points; ++j) {
        const auto& P = lin.points[j];
        double wdx = 0;
        for (size_t a = 0; a < P.blocks.size(); ++a) {
          const Block& A = blocks_[P.blocks[a]];
          const double* wa = P.w.data() + P.w_start[a];
          for (int r = 0; r < A.tangent; ++r) wdx += wa[r] * dx[A.offset + r];
        }
        dp[j] = -(P.g + wdx) / h_damped[j];
        quad += 2 * dp[j] * wdx + P.h * dp[j] * dp[j];
        lin_term += P.g * dp[j];
      }
      model_change = -(lin_term + 0.5 * quad);
      directional_derivative = lin_term;
      step_valid = std::isfinite(model_change) && model_change > 0;
    }
    sum.linear_time_s += seconds_since(tl);
    if (step_valid) {
      // Parameter tolerance: the step is negligible against the state.
      const double step_norm = std::sqrt(dx.squaredNorm() + dp.squaredNorm());
      double x_norm2 = 0;
      for (const auto& b : blocks_)
        if (!b.constant)
          for (int k = 0; k < b.size; ++k) x_norm2 += b.x[k] * b.x[k];
      if (step_norm <= o.parameter_tolerance * (std::sqrt(x_norm2) + o.parameter_tolerance)) {
        sum.termination = SchurLmSummary::Termination::kConvergence;
        break;
      }
      save();
      apply_step(1.0);
      // A candidate's Jacobians serve only the next iteration. After the last one there is none,
      // and a candidate that the function tolerance stops at is discarded; the latter is
      // expected when the model predicts a change below the tolerance. Those candidates are
      // evaluated for their cost alone (the same value bit for bit), and the Jacobians follow
      // only if the step is accepted after all.
      const bool last_iteration = it + 1 == o.max_iterations || last_by_time;
      const bool cost_first =
          o.defer_candidate_jacobians && (last_iteration || model_change <= o.function_tolerance * cost);
      sum.cost_only_candidates += cost_first;
      auto evaluate_candidate = [&](double* c) {
        return cost_first ? evaluate(c, nullptr, &trial_norms) : evaluate(c, &trial);
      };
      const auto tr = Clock::now();
      double new_cost = 0;
      bool ok = evaluate_candidate(&new_cost);
      sum.jacobian_time_s += seconds_since(tr);
      // Ceres, on a problem with bounds, runs a projected Armijo line search along the step
      // before judging it; without it, a step that is good in direction but too long for the
      // nonlinearity is only rejected and retried with more damping, which barely shortens it
      // when the damping is small against the curvature.
      if (o.line_search && (!ok || new_cost > cost + kArmijo * directional_derivative)) {
        const auto ts = Clock::now();
        double a = 1.0, fa = ok ? new_cost : std::numeric_limits<double>::infinity();
        bool found = false;
        for (int k = 0; k < kMaxLineSearchSteps && a > kMinLineSearchStep; ++k) {
          // Minimiser of the quadratic through f(0), f'(0) and f(a), kept within [1e-3 a, 0.6 a].
          double next = std::isfinite(fa) ? -directional_derivative * a * a / (2.0 * (fa - cost - directional_derivative * a))
                                          : 0.5 * a;
          if (!std::isfinite(next)) next = 0.5 * a;
          a = std::clamp(next, 1e-3 * a, 0.6 * a);
          restore();
          apply_step(a);
          ++sum.line_search_evaluations;
          if (evaluate(&fa, nullptr) && fa <= cost + kArmijo * a * directional_derivative) {
            found = true;
            break;
          }
          if (!std::isfinite(fa)) fa = std::numeric_limits<double>::infinity();
        }
        sum.residual_time_s += seconds_since(ts);
        restore();
        apply_step(found ? a : 1.0);
        if (found) {
          const auto tj = Clock::now();
          ok = evaluate_candidate(&new_cost);
          sum.jacobian_time_s += seconds_since(tj);
        }
      }
      if (!ok) {
        restore();
        step_valid = false;
      } else {
        // Ceres checks the function tolerance on the candidate before accepting it.
        if (std::abs(cost - new_cost) <= o.function_tolerance * cost) {
          restore();
          sum.termination = SchurLmSummary::Termination::kConvergence;
          break;
        }
        const double gain = (cost - new_cost) / model_change;
        bool accepted = gain > o.min_relative_decrease;
        if (accepted && cost_first && !last_iteration) {
          // The Jacobians at the accepted candidate (the same cost again).
          const auto tj = Clock::now();
          double again = 0;
          accepted = evaluate(&again, &trial);
          sum.jacobian_time_s += seconds_since(tj);
          ++sum.deferred_linearisations;
        }
        if (accepted) {
          cost = new_cost;
          if (cost_first && last_iteration)
            std::swap(lin.squared_norms, trial_norms);  // all that is read of lin after the loop
          else
            std::swap(lin, trial);
          ++sum.successful_steps;
          ++sum.iterations;
          radius = std::min(1e16, radius / std::max(1.0 / 3.0, 1.0 - std::pow(2.0 * gain - 1.0, 3)));
          decrease_factor = 2.0;
          continue;
        }
        restore();
      }
    }
    ++sum.unsuccessful_steps;
    ++sum.iterations;
    radius /= decrease_factor;
    decrease_factor *= 2.0;
    if (radius < 1e-32) {
      sum.termination = SchurLmSummary::Termination::kConvergence;
      break;
    }
  }
  sum.final_cost = cost;
  squared_norms_ = std::move(lin.squared_norms);
  sum.total_time_s = seconds_since(t0);
  return sum;
}

}  // namespace vti::backend
