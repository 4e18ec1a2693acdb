#include "core/estimator/rig.hpp"

#include "core/common/error.hpp"

namespace vti::estimator {

Rig make_rig(const Calibration& calib, const SensorOptions& sensors, double noise_scale) {
  require(sensors.cameras.size() == 1 || sensors.cameras.size() == 2,
          "sensors.cameras must list one (mono) or two (stereo) camera labels", {"", 0, "sensors.cameras"});
  Rig rig;
  for (const auto& label : sensors.cameras) {
    require(calib.has_camera(label), "the calibration has no camera '" + label + "'", {"", 0, "sensors.cameras"});
    const auto& c = calib.camera(label);
    RigCamera rc;
    rc.label = label;
    rc.undistorter = photometric::Undistorter(c.model);
    rc.K = rc.undistorter.pinhole();
    rc.T_b_c = c.T_b_c;
    rc.modality = c.modality;
    rc.bit_depth = c.bit_depth;
    rig.cams.push_back(std::move(rc));
  }
  rig.noise = imu::ImuNoise::from_calibration(calib.imu);
  rig.noise.gyro_noise_density *= noise_scale;
  rig.noise.accel_noise_density *= noise_scale;
  return rig;
}

}  // namespace vti::estimator
