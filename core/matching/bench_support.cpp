#include "core/matching/bench_support.hpp"

#include <map>

#include "core/io/image_io.hpp"
#include "core/matching/request_images.hpp"

namespace vti::matching::bench {

std::vector<GtPair> gt_pairs(const io::Dataset& ds, const MatchingOptions& mo) {
  std::map<int64_t, std::string> rgb, tir, second;
  for (const auto& r : ds.frames("cam0")) rgb[r.t_ns] = r.path;
  for (const auto& r : ds.frames(mo.tir_camera)) tir[r.t_ns] = r.path;
  if (mo.cpu.uses_second_view() && ds.calibration().has_camera(mo.second_view_camera))
    for (const auto& r : ds.frames(mo.second_view_camera)) second[r.t_ns] = r.path;
  const Calibration& calib = ds.calibration();
  const Modality second_modality =
      calib.has_camera(mo.second_view_camera) ? calib.camera(mo.second_view_camera).modality : Modality::kThermal;
  std::vector<GtPair> out;
  for (const auto& d : ds.depth_frames("cam0"))
    if (rgb.count(d.t_ns) && tir.count(d.t_ns))
      out.push_back({d, rgb[d.t_ns], tir[d.t_ns], second.count(d.t_ns) ? second[d.t_ns] : "", second_modality});
  return out;
}

MatchRequest read_request(const GtPair& pair, thermal::Fieldscale& fs, thermal::Fieldscale* fs2) {
  MatchRequest req;
  req.rgb_grey = read_grey_8u(pair.rgb_path);
  req.tir_8u = fs.process(io::read_image(pair.tir_path));
  if (fs2 && !pair.second_path.empty()) req.second_8u = read_matcher_image(pair.second_path, pair.second_modality, *fs2);
  return req;
}

}  // namespace vti::matching::bench
