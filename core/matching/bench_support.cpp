#include "core/matching/bench_support.hpp"

#include <map>
#include <opencv2/imgproc.hpp>

#include "core/io/image_io.hpp"

namespace vti::matching::bench {

std::vector<GtPair> gt_pairs(const io::Dataset& ds, const MatchingOptions& mo) {
  std::map<int64_t, std::string> rgb, tir, tir2;
  for (const auto& r : ds.frames("cam0")) rgb[r.t_ns] = r.path;
  for (const auto& r : ds.frames(mo.tir_camera)) tir[r.t_ns] = r.path;
  if (mo.cpu.uses_second_view() && ds.calibration().has_camera(mo.second_tir_camera))
    for (const auto& r : ds.frames(mo.second_tir_camera)) tir2[r.t_ns] = r.path;
  std::vector<GtPair> out;
  for (const auto& d : ds.depth_frames("cam0"))
    if (rgb.count(d.t_ns) && tir.count(d.t_ns)) out.push_back({d, rgb[d.t_ns], tir[d.t_ns], tir2.count(d.t_ns) ? tir2[d.t_ns] : ""});
  return out;
}

cv::Mat read_grey(const std::string& path) {
  cv::Mat m = io::read_image(path);
  if (m.channels() == 3) cv::cvtColor(m, m, cv::COLOR_BGR2GRAY);
  return m;
}

MatchRequest read_request(const GtPair& pair, thermal::Fieldscale& fs, thermal::Fieldscale* fs2) {
  MatchRequest req;
  req.rgb_grey = read_grey(pair.rgb_path);
  req.tir_8u = fs.process(io::read_image(pair.tir_path));
  if (fs2 && !pair.tir2_path.empty()) req.tir2_8u = fs2->process(io::read_image(pair.tir2_path));
  return req;
}

}  // namespace vti::matching::bench
