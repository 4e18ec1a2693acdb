#include "tests/matching/bench_support.hpp"

#include <map>

#include "core/io/image_io.hpp"
#include "core/matching/request_images.hpp"

namespace vti::matching::bench {

std::vector<GtPair> gt_pairs(const io::Dataset& ds, const MatchingOptions& mo) {
  std::map<int64_t, std::string> rgb, tir;
  for (const auto& r : ds.frames("cam0")) rgb[r.t_ns] = r.path;
  for (const auto& r : ds.frames(mo.tir_camera)) tir[r.t_ns] = r.path;
  std::vector<GtPair> out;
  for (const auto& d : ds.depth_frames("cam0"))
    if (rgb.count(d.t_ns) && tir.count(d.t_ns)) out.push_back({d, rgb[d.t_ns], tir[d.t_ns]});
  return out;
}

MatchRequest read_request(const GtPair& pair, thermal::Fieldscale& fs) {
  MatchRequest req;
  req.rgb_grey = read_grey_8u(pair.rgb_path);
  req.tir_8u = fs.process(io::read_image(pair.tir_path));
  return req;
}

}  // namespace vti::matching::bench
