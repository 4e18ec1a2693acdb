#include "eval/oracle/oracle.hpp"

#include <algorithm>
#include <cmath>
#include <functional>
#include <map>
#include <memory>

#include "core/backend/imu_factor.hpp"
#include "core/backend/parameter_blocks.hpp"
#include "core/common/error.hpp"
#include "core/estimator/camera_stream.hpp"
#include "core/frontend/coarse_tracker.hpp"
#include "core/frontend/epipolar_search.hpp"
#include "core/imu/interpolation.hpp"
#include "core/imu/preintegration.hpp"
#include "core/io/dataset.hpp"
#include "core/io/image_io.hpp"
#include "core/photometric/intensity.hpp"
#include "core/photometric/pattern.hpp"
#include "core/photometric/pixel_selector.hpp"
#include "core/thermal/column_pattern.hpp"

namespace vti::estimator {

namespace {

constexpr double kRad2Deg = 180.0 / M_PI;

struct Stats {
  std::vector<double> v;
  void add(double x) { v.push_back(x); }
  double mean() const {
    double s = 0;
    for (double x : v) s += x;
    return v.empty() ? NAN : s / v.size();
  }
  double pct(double p) const {
    if (v.empty()) return NAN;
    auto c = v;
    const size_t k = std::min(c.size() - 1, static_cast<size_t>(p / 100.0 * c.size()));
    std::nth_element(c.begin(), c.begin() + static_cast<long>(k), c.end());
    return c[k];
  }
};

const GroundTruthState* gt_at(const std::map<Timestamp, GroundTruthState>& gt, Timestamp t) {
  auto it = gt.find(t);
  return it == gt.end() ? nullptr : &it->second;
}

photometric::ImagePyramid prepare(const CameraStream& cam, const cv::Mat& raw, const EstimatorOptions& o,
                                  double destripe_px) {
  cv::Mat intensity = photometric::to_intensity(raw, cam.modality, cam.bit_depth, o.intensity);
  if (destripe_px > 0 && cam.modality == Modality::kThermal)
    intensity = thermal::remove_column_pattern(intensity, destripe_px);
  return photometric::ImagePyramid::build(cam.undistorter.apply(intensity));
}

// Rendered Z-depth at an undistorted (pinhole) pixel: map it into the distorted image the
// renderer wrote and take the nearest sample if its 3x3 neighbourhood is one surface.
double depth_at(const CameraModel& distorted, const cv::Mat& depth, double x, double y) {
  const Vec2 xn((x - distorted.cx) / distorted.fx, (y - distorted.cy) / distorted.fy);
  const Vec2 xd = distorted.distort(xn);
  const int u = static_cast<int>(std::lround(distorted.fx * xd.x() + distorted.cx));
  const int v = static_cast<int>(std::lround(distorted.fy * xd.y() + distorted.cy));
  if (u < 1 || v < 1 || u >= depth.cols - 1 || v >= depth.rows - 1) return 0;
  float lo = 1e30f, hi = 0;
  for (int dv = -1; dv <= 1; ++dv)
    for (int du = -1; du <= 1; ++du) {
      const float z = depth.at<float>(v + dv, u + du);
      lo = std::min(lo, z), hi = std::max(hi, z);
    }
  if (!(lo > 0) || hi > 1.02f * lo) return 0;
  return depth.at<float>(v, u);
}

struct GtPoint {
  photometric::HostPatch patch;
  double rho = 0;
};

std::vector<GtPoint> gt_points(const CameraStream& cam, const CameraModel& distorted, const photometric::ImagePyramid& pyr,
                               const cv::Mat& depth, const EstimatorOptions& o, int max_points) {
  const auto sel = photometric::select_pixels(pyr, o.selector, 8);
  std::vector<GtPoint> out;
  const size_t stride = std::max<size_t>(1, sel.size() / std::max(1, max_points));
  for (size_t i = 0; i < sel.size(); i += stride) {
    const double z = depth_at(distorted, depth, sel[i].x, sel[i].y);
    if (!(z > 0.3) || z > 150) continue;
    GtPoint p;
    p.patch = photometric::make_host_patch(pyr.level(0), Vec2(sel[i].x, sel[i].y), o.photometric.gradient_c);
    p.rho = 1.0 / z;
    out.push_back(p);
  }
  (void)cam;
  return out;
}

// Pattern samples of the points projected into the target at their true depth, shifted by
// (dx, dy) target pixels; an affine brightness is fitted by least squares, then the robust energy
// (residuals truncated at 20) is returned.
double shifted_energy(const std::vector<GtPoint>& pts, const CameraModel& Kh, const CameraModel& Kt,
                      const photometric::GradientImage& target, const SE3& T_t_h, double dx, double dy,
                      double* a_out = nullptr, double* b_out = nullptr) {
  std::vector<double> ih, it, w;
  for (const auto& p : pts)
    for (int k = 0; k < photometric::kPatternSize; ++k) {
      const Vec3 ray((p.patch.uv.x() + photometric::kPattern[k][0] - Kh.cx) / Kh.fx,
                     (p.patch.uv.y() + photometric::kPattern[k][1] - Kh.cy) / Kh.fy, 1.0);
      const Vec3 q = T_t_h * (ray / p.rho);
      if (q.z() < 0.1) continue;
      const double u = Kt.fx * q.x() / q.z() + Kt.cx + dx, v = Kt.fy * q.y() / q.z() + Kt.cy + dy;
      if (!target.inside(u, v, 2)) continue;
      ih.push_back(p.patch.intensity[k]);
      it.push_back(photometric::interpolate_intensity(target, u, v));
      w.push_back(p.patch.sqrt_weight[k] * p.patch.sqrt_weight[k]);
    }
  if (ih.size() < 20) return NAN;
  // Two passes: fit, then refit on the samples within the truncation.
  double a = 1, b = 0;
  for (int pass = 0; pass < 2; ++pass) {
    double sw = 0, sx = 0, sy = 0, sxx = 0, sxy = 0;
    for (size_t i = 0; i < ih.size(); ++i) {
      if (pass > 0 && std::abs(it[i] - a * ih[i] - b) > 20) continue;
      sw += w[i], sx += w[i] * ih[i], sy += w[i] * it[i], sxx += w[i] * ih[i] * ih[i], sxy += w[i] * ih[i] * it[i];
    }
    const double den = sw * sxx - sx * sx;
    if (std::abs(den) < 1e-9) break;
    a = (sw * sxy - sx * sy) / den;
    b = (sy - a * sx) / sw;
  }
  double e = 0;
  for (size_t i = 0; i < ih.size(); ++i) {
    const double r = it[i] - a * ih[i] - b;
    e += w[i] * std::min(r * r, 400.0);
  }
  if (a_out) *a_out = a;
  if (b_out) *b_out = b;
  return e / ih.size();
}

// Sub-pixel argmin of energy over a shift grid (parabola through the best sample).
double argmin_shift(const std::function<double(double)>& f, double range, double step) {
  std::vector<double> xs, es;
  for (double x = -range; x <= range + 1e-9; x += step) xs.push_back(x), es.push_back(f(x));
  size_t k = 0;
  for (size_t i = 0; i < es.size(); ++i)
    if (std::isfinite(es[i]) && (!std::isfinite(es[k]) || es[i] < es[k])) k = i;
  if (k == 0 || k + 1 >= es.size()) return xs[k];
  const double d = es[k - 1] - 2 * es[k] + es[k + 1];
  return d > 0 ? xs[k] + 0.5 * step * (es[k - 1] - es[k + 1]) / d : xs[k];
}

nlohmann::json imu_check(const io::Dataset& ds, const Rig& rig, const std::map<Timestamp, GroundTruthState>& gt,
                         const OracleOptions& oo, Logger& log) {
  Stats chi2, rot, pos, vel;
  const auto& imu = ds.imu();
  const Timestamp step = static_cast<Timestamp>(oo.imu_interval_s * 1e9);
  for (Timestamp t0 = imu.front().t_ns + 500'000'000; t0 + step < imu.back().t_ns; t0 += 500'000'000) {
    const Timestamp t1 = t0 + step;
    const auto* a = gt_at(gt, t0);
    const auto* b = gt_at(gt, t1);
    if (!a || !b) continue;
    auto pre = std::make_shared<imu::Preintegration>(imu::preintegrate(imu, t0, t1, a->gyro_bias, a->accel_bias, rig.noise));
    const backend::ImuFactor f(pre);
    backend::PoseBlock pa = backend::se3_to_block(a->T_w_b), pb = backend::se3_to_block(b->T_w_b);
    backend::SpeedBiasBlock sa, sb;
    backend::speed_bias_to_block(a->v_w, a->gyro_bias, a->accel_bias, sa.data());
    backend::speed_bias_to_block(b->v_w, b->gyro_bias, b->accel_bias, sb.data());
    const double* params[4] = {pa.data(), sa.data(), pb.data(), sb.data()};
    const backend::ImuFactorError e = f.error(params);
    chi2.add(e.chi2);
    rot.add(e.rotation_deg);
    vel.add(e.velocity_mps);
    pos.add(e.position_m);
  }
  log.info("oracle imu: {} intervals of {:.2f} s: chi2 mean {:.1f} p90 {:.1f} (15 dof); rot err mean {:.4f} deg; "
           "vel err mean {:.4f} m/s; pos err mean {:.4f} m",
           chi2.v.size(), oo.imu_interval_s, chi2.mean(), chi2.pct(90), rot.mean(), vel.mean(), pos.mean());
  return {{"intervals", chi2.v.size()}, {"chi2_mean", chi2.mean()}, {"chi2_p90", chi2.pct(90)},
          {"rot_err_deg_mean", rot.mean()}, {"vel_err_mean", vel.mean()}, {"pos_err_m_mean", pos.mean()}};
}

}  // namespace

nlohmann::json run_oracle(const std::string& sequence_dir, const EstimatorOptions& o, const OracleOptions& oo,
                          Logger& log) {
  const io::Dataset ds = io::Dataset::open(sequence_dir);
  require(!ds.groundtruth().empty(), "the oracle needs state_groundtruth_estimate0", {sequence_dir});
  const Rig rig = make_rig(ds.calibration(), o.sensors, o.intensity, o.preintegration.noise_scale);
  std::map<Timestamp, GroundTruthState> gt;
  for (const auto& s : ds.groundtruth()) gt[s.t_ns] = s;
  nlohmann::json out;
  out["imu"] = imu_check(ds, rig, gt, oo, log);

  const CameraStream& c0 = rig.cams[0];
  const CameraModel& dist0 = ds.calibration().camera(c0.label).model;
  const auto depth_recs = ds.depth_frames(c0.label);
  std::map<Timestamp, size_t> idx0, idx1;
  const auto& f0 = ds.frames(c0.label);
  for (size_t i = 0; i < f0.size(); ++i) idx0[f0[i].t_ns] = i;
  if (rig.stereo()) {
    const auto& f1 = ds.frames(rig.cams[1].label);
    for (size_t i = 0; i < f1.size(); ++i) idx1[f1[i].t_ns] = i;
  }
  const SE3 T_c_b = c0.T_b_c.inverse();
  const double baseline = rig.stereo() ? rig.T_c1_c0().translation().norm() : 0;

  Stats ratio, ddisp, shift_x, shift_y, ok_frac;
  Stats trk_rot, trk_pos, trk_rx, trk_ry, trk_rz, trk_px, trk_py, trk_pz, trk_fwd;
  int frames_used = 0;
  for (size_t d = 0; d < depth_recs.size(); d += static_cast<size_t>(std::max(1, oo.depth_stride))) {
    const Timestamp t = depth_recs[d].t_ns;
    auto i0 = idx0.find(t);
    if (i0 == idx0.end()) continue;
    const cv::Mat depth = io::read_exr_depth(depth_recs[d].path);
    const auto pyr0 = prepare(c0, ds.read_frame(c0.label, i0->second), o, oo.destripe_px);
    const auto pts = gt_points(c0, dist0, pyr0, depth, o, oo.max_points);
    if (pts.size() < 30) continue;
    ++frames_used;
    {
      Stats z;
      for (const auto& p : pts) z.add(1.0 / p.rho);
      log.info("oracle frame t={}: sky {:.0f}% of the depth map, point depth p10 {:.1f} median {:.1f} p90 {:.1f} m",
               format_seconds(t), 100.0 * (1.0 - cv::countNonZero(depth > 0) / static_cast<double>(depth.total())),
               z.pct(10), z.pct(50), z.pct(90));
    }
    // Static stereo at true depth.
    if (rig.stereo()) {
      auto i1 = idx1.find(t);
      if (i1 != idx1.end()) {
        const CameraStream& c1 = rig.cams[1];
        const auto pyr1 = prepare(c1, ds.read_frame(c1.label, i1->second), o, oo.destripe_px);
        const SE3 T_c1_c0 = rig.T_c1_c0();
        const auto& L1 = pyr1.level(0);
        const double sx = argmin_shift(
            [&](double dx) { return shifted_energy(pts, c0.K, c1.K, L1, T_c1_c0, dx, 0); }, 2.0, 0.1);
        const double sy = argmin_shift(
            [&](double dy) { return shifted_energy(pts, c0.K, c1.K, L1, T_c1_c0, 0, dy); }, 2.0, 0.1);
        double a = 1, b = 0;
        const double e0 = shifted_energy(pts, c0.K, c1.K, L1, T_c1_c0, 0, 0, &a, &b);
        shift_x.add(sx), shift_y.add(sy);
        {
          // Per point: its own best horizontal shift, to see whether a subset of points (where,
          // how far, how bright) carries the frame's shift.
          int n_bad = 0, n = 0;
          Stats bad_v, bad_z, bad_i, good_i, bad_u;
          for (const auto& p : pts) {
            double best = 1e30, best_dx = 0;
            for (double dx = -3; dx <= 3.001; dx += 0.25) {
              double e = 0;
              int cnt = 0;
              for (int k = 0; k < photometric::kPatternSize; ++k) {
                const Vec3 ray((p.patch.uv.x() + photometric::kPattern[k][0] - c0.K.cx) / c0.K.fx,
                               (p.patch.uv.y() + photometric::kPattern[k][1] - c0.K.cy) / c0.K.fy, 1.0);
                const Vec3 q = T_c1_c0 * (ray / p.rho);
                const double u = c1.K.fx * q.x() / q.z() + c1.K.cx + dx, v = c1.K.fy * q.y() / q.z() + c1.K.cy;
                if (!L1.inside(u, v, 2)) continue;
                const double r = photometric::interpolate_intensity(L1, u, v) - a * p.patch.intensity[k] - b;
                e += r * r, ++cnt;
              }
              if (cnt == photometric::kPatternSize && e < best) best = e, best_dx = dx;
            }
            if (best >= 1e30) continue;
            ++n;
            if (std::abs(best_dx) >= 1.0) {
              ++n_bad;
              bad_v.add(p.patch.uv.y()), bad_u.add(p.patch.uv.x()), bad_z.add(1 / p.rho), bad_i.add(p.patch.intensity[0]);
            } else {
              good_i.add(p.patch.intensity[0]);
            }
          }
          log.info("oracle stereo points t={}: {} of {} points prefer |shift| >= 1 px: row median {:.0f} col median "
                   "{:.0f} depth median {:.1f} m intensity median {:.0f} (others {:.0f})",
                   format_seconds(t), n_bad, n, bad_v.pct(50), bad_u.pct(50), bad_z.pct(50), bad_i.pct(50),
                   good_i.pct(50));
        }
        int ok = 0, tried = 0;
        Stats quad[4];
        for (const auto& p : pts) {
          const auto r = frontend::epipolar_search(p.patch, c0.K, c1.K, L1, T_c1_c0, o.stereo.min_rho, o.stereo.max_rho,
                                                   a, b, o.stereo);
          ++tried;
          if (!r.ok) continue;
          ratio.add(r.rho / p.rho);
          ddisp.add(c0.K.fx * baseline * (r.rho - p.rho));
          ok += std::abs(r.rho / p.rho - 1) < 0.05;
          quad[(p.patch.uv.x() < c0.K.width / 2 ? 0 : 1) + (p.patch.uv.y() < c0.K.height / 2 ? 0 : 2)].add(r.rho / p.rho);
        }
        log.info("oracle stereo quadrants t={}: rho_est/rho_gt median TL {:.3f} (n={}) TR {:.3f} (n={}) BL {:.3f} (n={}) "
                 "BR {:.3f} (n={})",
                 format_seconds(t), quad[0].pct(50), quad[0].v.size(), quad[1].pct(50), quad[1].v.size(), quad[2].pct(50),
                 quad[2].v.size(), quad[3].pct(50), quad[3].v.size());
        ok_frac.add(tried ? static_cast<double>(ok) / tried : 0);
        {
          // Selected pixels that see the sky (no rendered depth): what the depth search makes of them.
          const auto sel = photometric::select_pixels(pyr0, o.selector, 8);
          int sky = 0, sky_ok = 0;
          Stats sky_z;
          for (const auto& sp : sel) {
            const Vec2 xd = dist0.distort(Vec2((sp.x - dist0.cx) / dist0.fx, (sp.y - dist0.cy) / dist0.fy));
            const int u = static_cast<int>(std::lround(dist0.fx * xd.x() + dist0.cx));
            const int v = static_cast<int>(std::lround(dist0.fy * xd.y() + dist0.cy));
            if (u < 0 || v < 0 || u >= depth.cols || v >= depth.rows || depth.at<float>(v, u) > 0) continue;
            ++sky;
            const auto patch = photometric::make_host_patch(pyr0.level(0), Vec2(sp.x, sp.y), o.photometric.gradient_c);
            const auto r = frontend::epipolar_search(patch, c0.K, c1.K, L1, T_c1_c0, o.stereo.min_rho, o.stereo.max_rho,
                                                     a, b, o.stereo);
            if (r.ok) ++sky_ok, sky_z.add(1.0 / r.rho);
          }
          log.info("oracle sky t={}: {} of {} selected pixels see the sky; the depth search accepts {} of them "
                   "(depth median {:.1f} m)",
                   format_seconds(t), sky, sel.size(), sky_ok, sky_z.pct(50));
        }
        log.info("oracle stereo t={}: {} pts, best right-image shift dx {:+.2f} dy {:+.2f} px, energy@0 {:.1f}, "
                 "affine a {:.3f} b {:.1f}",
                 format_seconds(t), pts.size(), sx, sy, e0, a, b);
      }
    }
    // Temporal alignment against true depth, from the true relative pose.
    auto it = i0;
    for (int g = 0; g < oo.frame_gap && it != idx0.end(); ++g) ++it;
    if (it == idx0.end()) continue;
    const Timestamp t1 = it->first;
    const auto* sa = gt_at(gt, t);
    const auto* sb = gt_at(gt, t1);
    if (!sa || !sb) continue;
    const auto pyrn = prepare(c0, ds.read_frame(c0.label, it->second), o, oo.destripe_px);
    std::vector<frontend::DepthPoint> dps;
    if (oo.stereo_depth && rig.stereo() && idx1.count(t)) {
      // The same pixels at the depth the stereo search gives them (what the estimator uses).
      const CameraStream& c1 = rig.cams[1];
      const auto pyr1 = prepare(c1, ds.read_frame(c1.label, idx1[t]), o, oo.destripe_px);
      for (const auto& p : pts) {
        const auto r = frontend::epipolar_search(p.patch, c0.K, c1.K, pyr1.level(0), rig.T_c1_c0(), o.stereo.min_rho,
                                                 o.stereo.max_rho, 1.0, 0.0, o.stereo);
        if (r.ok) dps.push_back({p.patch.uv.x(), p.patch.uv.y(), r.rho});
      }
    } else {
      for (const auto& p : pts) dps.push_back({p.patch.uv.x(), p.patch.uv.y(), p.rho});
    }
    const frontend::TrackingReference ref(pyr0, c0.K, dps, o.tracking.coarse.max_levels);
    const SE3 T_gt = T_c_b * sb->T_w_b.inverse() * sa->T_w_b * c0.T_b_c;
    const frontend::CoarseTracker tracker(o.tracking.coarse);
    const auto r = tracker.track(ref, pyrn, T_gt, 0, 0);
    if (!r.success) {
      log.info("oracle temporal t={}->{}: tracking failed", format_seconds(t), format_seconds(t1));
      continue;
    }
    // The tracked target body pose against the true one, in the target body frame.
    const SE3 T_w_bn = sa->T_w_b * c0.T_b_c * r.T_new_ref.inverse() * T_c_b;
    const Vec3 dth = so3::log(Mat3(sb->T_w_b.rotation().transpose() * T_w_bn.rotation())) * kRad2Deg;
    const Vec3 dp = sb->T_w_b.rotation().transpose() * (T_w_bn.translation() - sb->T_w_b.translation());
    const double travelled = (sb->T_w_b.translation() - sa->T_w_b.translation()).norm();
    trk_rot.add(dth.norm()), trk_pos.add(dp.norm());
    trk_rx.add(dth.x()), trk_ry.add(dth.y()), trk_rz.add(dth.z());
    trk_px.add(dp.x()), trk_py.add(dp.y()), trk_pz.add(dp.z());
    if (travelled > 0.05) trk_fwd.add(dp.x() / travelled);
    log.info("oracle temporal t={}->{}: {} pts rmse {:.2f}: body rot err ({:+.3f} {:+.3f} {:+.3f}) deg, pos err "
             "({:+.4f} {:+.4f} {:+.4f}) m over {:.3f} m",
             format_seconds(t), format_seconds(t1), dps.size(), r.rmse, dth.x(), dth.y(), dth.z(), dp.x(), dp.y(),
             dp.z(), travelled);
  }
  if (rig.stereo()) {
    log.info("oracle stereo summary: {} frames; right-image shift dx mean {:+.3f} dy mean {:+.3f} px; depth search "
             "rho_est/rho_gt median {:.4f} (p10 {:.4f}, p90 {:.4f}), disparity err median {:+.3f} px, within 5%: "
             "{:.0f}% of points",
             shift_x.v.size(), shift_x.mean(), shift_y.mean(), ratio.pct(50), ratio.pct(10), ratio.pct(90),
             ddisp.pct(50), 100 * ok_frac.mean());
    out["stereo"] = {{"frames", shift_x.v.size()},       {"shift_dx_mean", shift_x.mean()},
                     {"shift_dy_mean", shift_y.mean()},   {"rho_ratio_median", ratio.pct(50)},
                     {"rho_ratio_p10", ratio.pct(10)},    {"rho_ratio_p90", ratio.pct(90)},
                     {"disparity_err_median", ddisp.pct(50)}, {"within_5pct", ok_frac.mean()}};
  }
  log.info("oracle temporal summary: {} pairs (gap {} frames): body rot err mean ({:+.4f} {:+.4f} {:+.4f}) deg, |.| "
           "mean {:.4f}; pos err mean ({:+.4f} {:+.4f} {:+.4f}) m, |.| mean {:.4f}; forward scale err median {:+.4f}",
           trk_rot.v.size(), oo.frame_gap, trk_rx.mean(), trk_ry.mean(), trk_rz.mean(), trk_rot.mean(), trk_px.mean(),
           trk_py.mean(), trk_pz.mean(), trk_pos.mean(), trk_fwd.pct(50));
  out["temporal"] = {{"pairs", trk_rot.v.size()},
                     {"rot_err_deg_mean", {trk_rx.mean(), trk_ry.mean(), trk_rz.mean()}},
                     {"rot_err_deg_abs_mean", trk_rot.mean()},
                     {"pos_err_m_mean", {trk_px.mean(), trk_py.mean(), trk_pz.mean()}},
                     {"pos_err_m_abs_mean", trk_pos.mean()},
                     {"forward_scale_err_median", trk_fwd.pct(50)}};
  out["frames_used"] = frames_used;
  return out;
}

}  // namespace vti::estimator
