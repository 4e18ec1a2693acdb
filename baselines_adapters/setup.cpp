#include <algorithm>

#include "baselines_adapters/baseline.hpp"
#include "core/common/error.hpp"

namespace vti::baselines {

Setup parse_setup(const std::string& name) {
  if (name == "stereo-rgb") return Setup::kStereoRgb;
  if (name == "stereo-tir") return Setup::kStereoTir;
  if (name == "mono-rgb") return Setup::kMonoRgb;
  if (name == "rgb-tir") return Setup::kRgbTir;
  throw Error("unknown set-up '" + name + "' (known: stereo-rgb, stereo-tir, mono-rgb, rgb-tir)", {"", 0, "setup"});
}

std::string setup_name(Setup s) {
  switch (s) {
    case Setup::kStereoRgb: return "stereo-rgb";
    case Setup::kStereoTir: return "stereo-tir";
    case Setup::kMonoRgb: return "mono-rgb";
    case Setup::kRgbTir: return "rgb-tir";
  }
  return "?";
}

std::string setup_group(Setup s) {
  switch (s) {
    case Setup::kStereoRgb: return "Stereo RGB";
    case Setup::kStereoTir: return "Stereo TIR";
    case Setup::kMonoRgb: return "Mono RGB";
    case Setup::kRgbTir: return "Cross-spectral";
  }
  return "?";
}

std::vector<std::string> setup_cameras(Setup s) {
  switch (s) {
    case Setup::kStereoRgb: return {"cam0", "cam1"};
    case Setup::kStereoTir: return {"cam2", "cam3"};
    case Setup::kMonoRgb: return {"cam0"};
    case Setup::kRgbTir: return {"cam0", "cam3"};
  }
  return {};
}

bool Adapter::supports(Setup s) const {
  const auto all = setups();
  return std::find(all.begin(), all.end(), s) != all.end();
}

}  // namespace vti::baselines
