#pragma once
// Shared fixtures for the estimator's stage tests: a rig calibration of test cameras, static IMU
// samples, prepared frames, and a KeyframeSink double that stands in for the backend.
#include <deque>
#include <memory>
#include <string>
#include <vector>

#include "core/estimator/backend.hpp"
#include "core/estimator/imu_buffer.hpp"
#include "tests/frontend/plane_scene.hpp"

namespace vti::estimator::test {

/// cam0, cam1 RGB and cam2, cam3 TIR test cameras (pinhole, 0.3 m baselines along x).
inline Calibration test_calibration() {
  Calibration calib;
  const char* labels[4] = {"cam0", "cam1", "cam2", "cam3"};
  for (int i = 0; i < 4; ++i) {
    CameraCalibration c;
    c.label = labels[i];
    c.model = vti::test::test_camera();
    c.modality = i < 2 ? Modality::kRgb : Modality::kThermal;
    c.bit_depth = i < 2 ? 8 : 14;
    c.T_b_c = SE3(Mat3::Identity(), Vec3(0.3 * (i % 2), 0.05 * (i / 2), 0));
    calib.cameras.push_back(c);
  }
  return calib;
}

/// Resting IMU at 200 Hz over [t0, t1]: gravity only.
inline void add_static_imu(ImuBuffer* imu, Timestamp t0, Timestamp t1) {
  for (Timestamp t = t0; t <= t1; t += 5'000'000) {
    ImuSample s;
    s.t_ns = t;
    s.accel = Vec3(0, 0, 9.81);
    imu->add(s);
  }
}

/// A frame whose first `valid` cameras carry an image (no pyramid unless `host` is given).
inline PendingFramePtr frame_at(Timestamp t, size_t cams, size_t valid, const cv::Mat& host = {}) {
  auto pf = std::make_shared<PreparedFrame>();
  pf->t_ns = t;
  pf->cams.resize(cams);
  for (size_t c = 0; c < valid && c < cams; ++c) pf->cams[c].valid = true;
  if (!host.empty()) pf->cams[0].pyramid = photometric::ImagePyramid::build(host);
  return pf;
}

/// The backend's part in the start, scripted: accepts or rejects the stereo start's keyframe
/// (at once, or when told, as the real-time window thread would), and publishes references.
class ScriptedBackend final : public KeyframeSink {
 public:
  enum class Verdict { kAccept, kReject, kLater };
  Verdict verdict = Verdict::kAccept;
  std::vector<KeyframeJob> jobs;
  std::string message;

  void submit(KeyframeJob job) override {
    last_t_ = job.frame->t_ns;
    jobs.push_back(job);
    if (!job.bootstrap || verdict == Verdict::kLater) return;
    decide(verdict == Verdict::kAccept);
  }
  /// Real time: the window thread's verdict on the pending stereo start.
  void decide(bool accept) {
    if (!accept) {
      result_ = BootstrapResult::kRejected;
      return;
    }
    publish(0, jobs.back().frame->t_ns, 0);
    result_ = BootstrapResult::kAccepted;
  }
  void publish(int kf_id, Timestamp t, int epoch) {
    auto ref = std::make_shared<Reference>();
    ref->kf_id = kf_id;
    ref->t_ns = t;
    ref->epoch = epoch;
    ref->metric = epoch > 0;
    ref->tracking = std::make_shared<frontend::TrackingReference>();
    ref_ = ref;
  }
  ReferencePtr reference() const override { return ref_; }
  BootstrapResult bootstrap_result() const override { return result_; }
  void clear_bootstrap_result() override { result_ = BootstrapResult::kNone; }
  std::string imu_init_message() const override { return message; }
  bool idle() const override { return true; }
  Timestamp last_submit_t() const override { return last_t_; }

 private:
  ReferencePtr ref_;
  BootstrapResult result_ = BootstrapResult::kNone;
  Timestamp last_t_ = -1;
};

}  // namespace vti::estimator::test
