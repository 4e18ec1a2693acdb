#include "core/estimator/window.hpp"

#include <ceres/problem.h>
#include <ceres/solver.h>

#include <algorithm>
#include <cmath>

#include "core/backend/inverse_depth_prior_factor.hpp"
#include "core/backend/state_prior_factor.hpp"
#include "core/photometric/affine_prior_cost.hpp"

namespace vti::estimator {

namespace {
// Inverse depths stay positive: a point cannot cross behind its host camera.
constexpr double kMinInverseDepth = 1e-4;
}  // namespace

SlidingWindow::SlidingWindow(const Rig& rig, const EstimatorOptions& options, Logger* log)
    : rig_(rig), o_(options), log_(log) {
  if (o_.photometric.window_weight != 1.0)
    photo_loss_ = std::make_unique<ceres::ScaledLoss>(nullptr, o_.photometric.window_weight, ceres::DO_NOT_TAKE_OWNERSHIP);
  // The prior residual is already whitened (units of sigma): Huber at huber_sigmas.
  prior_loss_ = std::make_unique<ceres::HuberLoss>(o_.priors.huber_sigmas);
}
SlidingWindow::~SlidingWindow() = default;

void SlidingWindow::add_keyframe(std::unique_ptr<Keyframe> kf) { kfs_.push_back(std::move(kf)); }

bool SlidingWindow::projects_inside(const Keyframe& h, const MapPoint& p, const Keyframe& t) const {
  const auto& cam = rig_.cams[static_cast<size_t>(p.cam)];
  const Vec3 ray((p.patch.uv.x() - cam.K.cx) / cam.K.fx, (p.patch.uv.y() - cam.K.cy) / cam.K.fy, 1.0);
  const SE3 T_ct_ch = cam.T_b_c.inverse() * t.T_w_b().inverse() * h.T_w_b() * cam.T_b_c;
  const Vec3 q = T_ct_ch * (ray / p.rho);
  if (q.z() <= 0.05) return false;
  const double u = cam.K.fx * q.x() / q.z() + cam.K.cx, v = cam.K.fy * q.y() / q.z() + cam.K.cy;
  return u >= 4 && v >= 4 && u < cam.K.width - 5 && v < cam.K.height - 5;
}

void SlidingWindow::build(backend::SchurLmProblem* problem, std::vector<std::unique_ptr<ceres::CostFunction>>* costs,
                          std::vector<Residual>* residuals, int only) {
  const bool all = only < 0;
  auto mine = [&](size_t i) { return all || static_cast<int>(i) == only; };
  const bool imu = imu_on();
  const size_t ncam = rig_.cams.size();
  std::vector<photometric::PhotometricResidualSettings> settings(ncam);
  for (size_t c = 0; c < ncam; ++c) {
    settings[c].huber = o_.photometric.huber;
    if (rig_.cams[c].modality == Modality::kRgb) settings[c].saturation = o_.photometric.saturation_level;
  }
  auto add = [&](ceres::CostFunction* c, const std::vector<double*>& blocks, ceres::LossFunction* loss = nullptr) {
    costs->emplace_back(c);
    problem->add_residual(c, loss, blocks);
    return c;
  };
  const size_t n = kfs_.size();
  for (size_t i = 0; i < n; ++i) {
    Keyframe& kf = *kfs_[i];
    problem->add_frame_block(kf.pose.data(), backend::kPoseSize, &pose_manifold_);
    if (imu) problem->add_frame_block(kf.speed_bias.data(), backend::kSpeedBiasSize);
    for (size_t c = 0; c < rig_.cams.size(); ++c) problem->add_frame_block(kf.affine[c].data(), 2);
  }
  // Factors touching keyframe `only` (for its marginalisation) or all (for the solve).
  for (size_t i = 0; i < n; ++i) {
    Keyframe& kf = *kfs_[i];
    if (!mine(i)) continue;
    for (size_t c = 0; c < rig_.cams.size(); ++c)
      add(new photometric::AffinePriorCost(0, 0, o_.window.affine_prior_sigma_a, o_.window.affine_prior_sigma_b),
          {kf.affine[c].data()});
  }
  if (first_prior_active_ && mine(0)) {
    Keyframe& kf = *kfs_[0];
    if (imu) {
      PriorMean& m = first_prior_mean_;
      if (m.kf_id != kf.id) m = {kf.id, kf.T_w_b(), kf.velocity(), kf.gyro_bias(), kf.accel_bias()};
      const auto W = backend::state_prior_sqrt_information(o_.window.first_state_prior, m.T_w_b);
      add(new backend::StatePriorFactor(m.T_w_b, m.v_w, m.bg, m.ba, W), {kf.pose.data(), kf.speed_bias.data()});
    } else if (all) {
      problem->set_constant(kf.pose.data());
    }
  }
  if (imu)
    for (size_t i = 1; i < n; ++i) {
      if (!mine(i) && !mine(i - 1)) continue;
      if (!kfs_[i]->preint) continue;
      add(new backend::ImuFactor(kfs_[i]->preint),
          {kfs_[i - 1]->pose.data(), kfs_[i - 1]->speed_bias.data(), kfs_[i]->pose.data(), kfs_[i]->speed_bias.data()});
    }
  // Always: a marginalisation replaces this prior by the one it builds, which must contain it.
  if (marg_factor_) {
    problem->add_residual(marg_factor_.get(), nullptr, marg_blocks_);
  }
  const auto& cam0 = rig_.cams[0];
  // Temporal residuals pair a camera with itself in another keyframe (a TIR-hosted point is seen
  // in the TIR camera, an RGB-hosted one in the RGB camera).
  std::vector<std::shared_ptr<const photometric::PhotometricCameraPair>> temporal_pair(ncam);
  for (size_t c = 0; c < ncam; ++c)
    if (rig_.cams[c].hosts_points)
      temporal_pair[c] = photometric::PhotometricCameraPair::make(rig_.cams[c].K, rig_.cams[c].K, rig_.cams[c].T_b_c,
                                                                 rig_.cams[c].T_b_c, settings[c]);
  const auto stereo_pair =
      rig_.stereo() ? std::make_shared<const photometric::StereoCameraPair>(
                          photometric::StereoCameraPair{cam0.K, rig_.cams[1].K, rig_.T_c1_c0(), settings[0]})
                    : nullptr;
  // Per host: the point blocks with their stereo and prior residuals, then the temporal residuals
  // grouped by target keyframe, so that consecutive evaluations read one target image in the
  // order of the host's pixels (cache locality) rather than hopping between all of them.
  for (size_t h = 0; h < n; ++h) {
    if (!mine(h)) continue;
    Keyframe& host = *kfs_[h];
    std::vector<std::vector<size_t>> points_of_target(n);
    for (size_t pi = 0; pi < host.points.size(); ++pi) {
      MapPoint& p = host.points[pi];
      if (p.dropped) continue;
      const size_t c = static_cast<size_t>(p.cam);
      bool any = false;
      for (size_t t = 0; t < n; ++t) {
        if (t == h) continue;
        Keyframe& tg = *kfs_[t];
        if (!tg.frame->valid(c) || p.is_outlier_for(tg.id) || !projects_inside(host, p, tg)) continue;
        points_of_target[t].push_back(pi);
        any = true;
      }
      const bool stereo = rig_.stereo() && c == 0 && host.frame->stereo_usable() && !p.is_outlier_for(-1);
      if (!any && !stereo) continue;
      problem->add_point_block(&p.rho, kMinInverseDepth);
      if (stereo) {
        add(new photometric::StaticStereoCost(p.patch, stereo_pair, photometric::IntensityImage::of(host.frame->cams[1].pyramid.image(0))),
            {&p.rho, host.affine[0].data(), host.affine[1].data()}, photo_loss_.get());
        residuals->push_back({Residual::Kind::kStereo, h, h, pi, problem->num_residual_blocks() - 1});
      }
      if (p.prior_sigma > 0)
        add(new backend::InverseDepthPriorFactor(p.rho_prior, p.prior_sigma), {&p.rho},
            p.metric_prior ? prior_loss_.get() : nullptr);
    }
    for (size_t t = 0; t < n; ++t) {
      Keyframe& tg = *kfs_[t];
      for (size_t pi : points_of_target[t]) {
        MapPoint& p = host.points[pi];
        const size_t c = static_cast<size_t>(p.cam);
        add(new photometric::PhotometricCost(p.patch, temporal_pair[c], photometric::IntensityImage::of(tg.frame->cams[c].pyramid.image(0))),
            {host.pose.data(), tg.pose.data(), &p.rho, host.affine[c].data(), tg.affine[c].data()}, photo_loss_.get());
        residuals->push_back({Residual::Kind::kPhoto, h, t, pi, problem->num_residual_blocks() - 1});
      }
    }
  }
}

void SlidingWindow::solve_with_schur_lm(backend::SchurLmProblem& problem, WindowSolveStats* st) const {
  backend::SchurLmOptions so;
  so.max_iterations = o_.window.max_iterations;
  so.function_tolerance = o_.window.function_tolerance;
  so.max_time_s = o_.window.max_solver_time_s;
  so.threads = o_.window.solver_threads;
  const backend::SchurLmSummary sum = problem.solve(so);
  if (log_)
    log_->debug("solve: schur-lm jac {:.1f} ms res {:.1f} ms lin {:.1f} ms total {:.1f} ms ok {} bad {} term {} "
                "cost-only {} deferred {} time-capped {}",
                1e3 * sum.jacobian_time_s, 1e3 * sum.residual_time_s, 1e3 * sum.linear_time_s,
                1e3 * sum.total_time_s, sum.successful_steps, sum.unsuccessful_steps, static_cast<int>(sum.termination),
                sum.cost_only_candidates, sum.deferred_linearisations, sum.stopped_by_time ? 1 : 0);
  st->ok = sum.usable;
  st->iterations = sum.iterations;
  st->initial_cost = sum.initial_cost;
  st->final_cost = sum.final_cost;
}

void SlidingWindow::solve_with_ceres(const backend::SchurLmProblem& window_problem, WindowSolveStats* st) const {
  ceres::Problem::Options po;
  po.cost_function_ownership = ceres::DO_NOT_TAKE_OWNERSHIP;
  po.manifold_ownership = ceres::DO_NOT_TAKE_OWNERSHIP;
  po.loss_function_ownership = ceres::DO_NOT_TAKE_OWNERSHIP;
  po.disable_all_safety_checks = true;  // the blocks are built here, consistently, every solve
  ceres::Problem problem(po);
  window_problem.export_to(&problem);
  ceres::Solver::Options so;
  // Points (1-d inverse depths) are eliminated first; what remains is the reduced keyframe system
  // of at most max_keyframes * (6 + 9 + 2 * cameras) unknowns, dense and tiny: DENSE_SCHUR avoids
  // the sparse Cholesky and its per-cell locking. Ceres finds the elimination ordering itself, in
  // program order: an explicit ParameterBlockOrdering sorts blocks by address, which differs
  // between runs and would break blocking mode's bit-identical output.
  so.linear_solver_type = ceres::DENSE_SCHUR;
  so.max_num_iterations = o_.window.max_iterations;
  so.function_tolerance = o_.window.function_tolerance;
  so.max_solver_time_in_seconds = o_.window.max_solver_time_s;
  so.num_threads = 1;  // deterministic, and the tracking thread needs the other core
  so.minimizer_progress_to_stdout = false;
  so.logging_type = ceres::SILENT;
  ceres::Solver::Summary summary;
  ceres::Solve(so, &problem, &summary);
  if (log_)
    log_->debug("solve: ceres pre {:.1f} ms jac {:.1f} ms res {:.1f} ms lin {:.1f} ms total {:.1f} ms ok {} bad {} term {}",
                1e3 * summary.preprocessor_time_in_seconds, 1e3 * summary.jacobian_evaluation_time_in_seconds,
                1e3 * summary.residual_evaluation_time_in_seconds, 1e3 * summary.linear_solver_time_in_seconds,
                1e3 * summary.total_time_in_seconds, summary.num_successful_steps, summary.num_unsuccessful_steps,
                static_cast<int>(summary.termination_type));
  st->ok = summary.IsSolutionUsable();
  st->iterations = static_cast<int>(summary.iterations.size());
  st->initial_cost = summary.initial_cost;
  st->final_cost = summary.final_cost;
}

WindowSolveStats SlidingWindow::optimize() {
  WindowSolveStats st;
  if (kfs_.empty()) return st;
  backend::SchurLmProblem problem;
  std::vector<std::unique_ptr<ceres::CostFunction>> costs;
  std::vector<Residual> residuals;
  // Biases that moved beyond first-order validity: re-integrate about the current estimate.
  if (imu_on())
    for (size_t i = 1; i < kfs_.size(); ++i) {
      auto& pre = kfs_[i]->preint;
      const Keyframe& prev = *kfs_[i - 1];
      if (pre && pre->needs_repropagation(prev.gyro_bias(), prev.accel_bias(), o_.preintegration))
        pre->repropagate(prev.gyro_bias(), prev.accel_bias());
    }
  build(&problem, &costs, &residuals, -1);
  st.residual_blocks = problem.num_residual_blocks();
  if (o_.window.solver == "ceres") solve_with_ceres(problem, &st);
  else solve_with_schur_lm(problem, &st);
  // A solve that produced non-finite states is undone by the caller's NaN check; here we only
  // reject outliers: per target frame, TH = (0.5 base + 0.5 factor e)^2 with e = sqrt of the
  // 70th-percentile energy (FACTS.md A).
  // One threshold per (target keyframe, camera): the modalities' residual levels differ.
  const size_t ncam = rig_.cams.size();
  const size_t stereo_key = kfs_.size() * ncam;
  auto key_of = [&](const Residual& r) {
    return r.kind == Residual::Kind::kStereo
               ? stereo_key
               : r.target * ncam + static_cast<size_t>(kfs_[r.host]->points[r.point].cam);
  };
  std::vector<std::vector<double>> energies(stereo_key + 1);
  std::vector<double> e_of(residuals.size());
  // schur-lm leaves every residual's |r|^2 at its final state; after Ceres they are evaluated.
  if (!st.ok || o_.window.solver != "schur-lm") problem.update_squared_norms();
  for (size_t i = 0; i < residuals.size(); ++i) {
    const auto& r = residuals[i];
    e_of[i] = problem.squared_norms()[r.problem_index];
    if (r.kind == Residual::Kind::kPhoto) ++st.camera_residuals[static_cast<size_t>(kfs_[r.host]->points[r.point].cam) % 2];
    energies[key_of(r)].push_back(e_of[i]);
  }
  std::vector<double> th(energies.size(), 1e30);
  for (size_t k = 0; k < energies.size(); ++k) {
    auto v = energies[k];
    if (v.size() < 10) continue;
    std::nth_element(v.begin(), v.begin() + static_cast<long>(0.7 * v.size()), v.end());
    const double e = std::sqrt(v[static_cast<size_t>(0.7 * v.size())]);
    const double t = 0.5 * o_.photometric.outlier_th_base + 0.5 * o_.photometric.outlier_th_factor * e;
    // Energies are per 8-pixel pattern, as DSO's; never below its fixed 12^2 per pixel.
    th[k] = std::max(t * t, 144.0 * photometric::kPatternSize);
  }
  for (auto& kf : kfs_)
    for (auto& p : kf->points) p.good_residuals = 0;
  double inlier_energy = 0;
  for (size_t i = 0; i < residuals.size(); ++i) {
    const auto& r = residuals[i];
    MapPoint& p = kfs_[r.host]->points[r.point];
    if (e_of[i] > th[key_of(r)]) {
      p.outlier_targets.push_back(r.kind == Residual::Kind::kStereo ? -1 : kfs_[r.target]->id);
      ++st.outliers_removed;
    } else {
      ++p.good_residuals;
      ++st.inlier_residuals;
      inlier_energy += e_of[i];
    }
  }
  st.photometric_residuals = static_cast<int>(residuals.size());
  st.inlier_rms = st.inlier_residuals > 0 ? std::sqrt(inlier_energy / (st.inlier_residuals * photometric::kPatternSize)) : 0;
  if (imu_on() && kfs_.size() >= 2 && kfs_.back()->preint) {
    const Keyframe& a = *kfs_[kfs_.size() - 2];
    const Keyframe& b = *kfs_.back();
    const backend::ImuFactor f(b.preint);
    const double* params[4] = {a.pose.data(), a.speed_bias.data(), b.pose.data(), b.speed_bias.data()};
    const backend::ImuFactorError e = f.error(params);
    st.imu_rotation_error_deg = e.rotation_deg;
    st.imu_position_error_m = e.position_m;
    st.imu_chi2 = e.chi2;
  }
  // A camera missing from some keyframe (a NUC): its points may have no target for a while.
  std::array<bool, 2> gap{};
  for (const auto& kf : kfs_)
    for (size_t c = 0; c < ncam && c < gap.size(); ++c) gap[c] = gap[c] || !kf->frame->valid(c);
  for (auto& kf : kfs_)
    for (auto& p : kf->points) {
      if (p.dropped) continue;
      if (!(p.rho > 1e-4) || !std::isfinite(p.rho)) p.dropped = true;
      // A point of an older keyframe with no residual left carries nothing; the newest keyframe's
      // points have no targets yet and keep their stereo depth, and so do points of a camera
      // that is missing from a keyframe (they wait for the next keyframe with its image).
      else if (p.good_residuals == 0 && kf.get() != kfs_.back().get() &&
               !(gap[static_cast<size_t>(p.cam) % 2] && p.outlier_targets.empty()))
        p.dropped = true;
      if (!p.dropped) ++st.points;
    }
  return st;
}

namespace {
bool has_metric_prior(const MapPoint& p) { return !p.dropped && p.metric_prior && p.prior_sigma > 0; }
bool hosts_metric_priors(const Keyframe& kf) {
  return std::any_of(kf.points.begin(), kf.points.end(), has_metric_prior);
}
}  // namespace

int SlidingWindow::prior_landmarks() const {
  int n = 0;
  for (const auto& kf : kfs_)
    for (const auto& p : kf->points) n += has_metric_prior(p);
  return n;
}

size_t SlidingWindow::marginalisation_index() const {
  const auto& w = o_.window;
  // Without an IMU the oldest keyframe holds the gauge.
  if (w.min_prior_landmarks <= 0 || !imu_on()) return 0;
  if (prior_landmarks() >= w.min_prior_landmarks) return 0;
  // The oldest keyframes hosting priors are kept, at most max_extra_keyframes of them; the
  // oldest other one goes (never the newest: it is the tracking reference).
  int kept = 0;
  for (size_t k = 0; k + 1 < kfs_.size(); ++k) {
    if (!hosts_metric_priors(*kfs_[k]) || kept >= w.max_extra_keyframes) return k;
    ++kept;
  }
  return 0;
}

void SlidingWindow::marginalize_keyframe(size_t k) {
  Keyframe& old = *kfs_[k];
  backend::SchurLmProblem problem;
  std::vector<std::unique_ptr<ceres::CostFunction>> costs;
  std::vector<Residual> residuals;
  // Everything that touches keyframe k's own states: its IMU factors to both neighbours (the
  // prior then links them: DM-VIO's marginalisation of a middle keyframe), its points' residuals,
  // the previous prior. Residuals of other points targeting it are dropped, not marginalised
  // (DSO), so the prior holds no point.
  build(&problem, &costs, &residuals, static_cast<int>(k));
  std::vector<double*> drop = {old.pose.data()};
  if (imu_on()) drop.push_back(old.speed_bias.data());
  for (size_t c = 0; c < rig_.cams.size(); ++c) drop.push_back(old.affine[c].data());
  for (auto& p : old.points)
    if (problem.has_block(&p.rho)) drop.push_back(&p.rho);
  backend::MarginalizationInfo info(o_.window.marginalization);
  info.add_from_problem(problem, drop);
  std::unique_ptr<backend::MarginalizationFactor> next;
  if (info.marginalize(drop)) {
    next.reset(info.make_factor());
    marg_blocks_ = info.kept_blocks();
  } else {
    marg_blocks_.clear();
  }
  marg_factor_ = std::move(next);
  export_points(old, &info);
}

std::vector<StampedPose> SlidingWindow::marginalize() {
  std::vector<StampedPose> out;
  while (static_cast<int>(kfs_.size()) > o_.window.max_keyframes) {
    const size_t k = marginalisation_index();
    if (k > 0) ++kept_for_priors_;
    Keyframe& old = *kfs_[k];
    if (o_.window.marginalize && kfs_.size() > 1)
      marginalize_keyframe(k);
    else
      export_points(old, nullptr);  // map export
    out.push_back({old.t_ns, old.T_w_b()});
    kfs_.erase(kfs_.begin() + static_cast<long>(k));
    // The IMU factor from the removed keyframe to its successor is in the prior now.
    if (k < kfs_.size()) kfs_[k]->preint.reset();
    if (k == 0) first_prior_active_ = false;
    if (!imu_on() && !o_.window.marginalize) first_prior_active_ = true;  // keeps a gauge
  }
  return out;
}

std::vector<frontend::DepthPoint> SlidingWindow::depth_points_in_newest(int max_points, size_t c) const {
  std::vector<frontend::DepthPoint> pts;
  if (kfs_.empty()) return pts;
  const auto& cam = rig_.cams[c];
  const Keyframe& nw = *kfs_.back();
  const SE3 T_c_w = cam.T_b_c.inverse() * nw.T_w_b().inverse();
  for (const auto& kf : kfs_) {
    const SE3 T_cn_ch = T_c_w * kf->T_w_b() * cam.T_b_c;
    for (const auto& p : kf->points) {
      if (p.dropped || static_cast<size_t>(p.cam) != c || !(p.rho > 0)) continue;
      const Vec3 ray((p.patch.uv.x() - cam.K.cx) / cam.K.fx, (p.patch.uv.y() - cam.K.cy) / cam.K.fy, 1.0);
      const Vec3 q = T_cn_ch * (ray / p.rho);
      if (q.z() <= 0.05) continue;
      const double u = cam.K.fx * q.x() / q.z() + cam.K.cx, v = cam.K.fy * q.y() / q.z() + cam.K.cy;
      if (u < 2 || v < 2 || u > cam.K.width - 3 || v > cam.K.height - 3) continue;
      pts.push_back({u, v, 1.0 / q.z()});
    }
  }
  if (static_cast<int>(pts.size()) > max_points) {
    std::vector<frontend::DepthPoint> kept;
    const double step = static_cast<double>(pts.size()) / max_points;
    for (int i = 0; i < max_points; ++i) kept.push_back(pts[static_cast<size_t>(i * step)]);
    pts = std::move(kept);
  }
  return pts;
}

std::vector<StampedPose> SlidingWindow::poses() const {
  std::vector<StampedPose> out;
  for (const auto& kf : kfs_) out.push_back({kf->t_ns, kf->T_w_b()});
  return out;
}

}  // namespace vti::estimator
