// vti srw-map: pictures of the Spectral Reliability Weight and of Fieldscale.
//   --sequence DIR --frame N --out PNG   the paper's Fig. 3 for frame N of cam0 and the cam2
//                                        frame at its stamp (RGB, TIR, SRW maps, DoG responses)
//   --raw PNG --out PNG [--bit-depth B]  one raw thermal frame: min-max | Fieldscale | SRW | DoG
#include <cmath>
#include <cstdio>
#include <memory>

#include "core/common/error.hpp"
#include "core/config/config.hpp"
#include "core/io/dataset.hpp"
#include "core/io/image_io.hpp"
#include "core/srw/srw_render.hpp"
#include "core/thermal/fieldscale.hpp"
#include "core/vti/commands.hpp"

namespace vti::cli {

namespace {

struct SrwMapArgs {
  std::string sequence, raw, out, config_file;
  int frame = 0;
  int bit_depth = 14;
  double scale = 0.5;
};

srw::SrwOptions load_options(const std::string& file) {
  return file.empty() ? srw::SrwOptions{} : config::load_file<srw::SrwOptions>(file);
}

int run_sequence(const SrwMapArgs& a) {
  const io::Dataset ds = io::Dataset::open(a.sequence);
  const auto& rgb_frames = ds.frames("cam0");
  const auto& tir_frames = ds.frames("cam2");
  require(a.frame >= 0 && a.frame < static_cast<int>(rgb_frames.size()),
          "frame " + std::to_string(a.frame) + " out of range (cam0 has " + std::to_string(rgb_frames.size()) + ")",
          {"", 0, "--frame"});
  require(!tir_frames.empty(), "the sequence has no cam2 frames", {a.sequence, 0, "cam2"});
  const int64_t t = rgb_frames[a.frame].t_ns;
  // Nearest TIR frame in time (a NUC may have dropped the synchronous one).
  size_t best = 0;
  for (size_t i = 1; i < tir_frames.size(); ++i)
    if (std::llabs(tir_frames[i].t_ns - t) < std::llabs(tir_frames[best].t_ns - t)) best = i;
  const cv::Mat rgb = io::read_image(rgb_frames[a.frame].path);
  const cv::Mat tir = io::read_image(tir_frames[best].path);
  const cv::Mat tir8 = thermal::Fieldscale().process(tir);
  const cv::Mat fig = srw::render_srw_figure(rgb, tir, tir8, load_options(a.config_file), a.scale);
  io::write_png(a.out, fig, 9);
  std::printf("wrote %s (cam0 %lld, cam2 %lld, |dt| %.1f ms)\n", a.out.c_str(), static_cast<long long>(t),
              static_cast<long long>(tir_frames[best].t_ns), std::llabs(tir_frames[best].t_ns - t) * 1e-6);
  return 0;
}

int run_raw(const SrwMapArgs& a) {
  const cv::Mat raw = io::read_image(a.raw);
  require(raw.channels() == 1, "expected a single-channel raw thermal image", {a.raw, 0, ""});
  const srw::SrwOptions opt = load_options(a.config_file);
  const cv::Mat unit = srw::to_unit(raw, a.bit_depth);
  const srw::SrwMap m = srw::compute_srw_unit(unit, a.bit_depth, opt);
  double lo, hi;
  cv::minMaxLoc(raw, &lo, &hi);
  const std::vector<srw::Panel> panels{
      {srw::display_image(raw), cv::format("raw, min-max %d..%d", static_cast<int>(lo), static_cast<int>(hi))},
      {srw::display_image(thermal::Fieldscale().process(raw)), "Fieldscale"},
      {srw::colourise(m.srw), cv::format("SRW  HNR %.3f", m.hnr)},
      {srw::colourise(srw::dog_response(unit)), "DoG"},
  };
  io::write_png(a.out, srw::compose_grid(panels, 2, a.scale), 9);
  std::printf("wrote %s (HNR %.3f, score %.3e)\n", a.out.c_str(), m.hnr, m.hnr_score);
  return 0;
}

}  // namespace

void add_srw_map_command(CLI::App& app, Action* action) {
  auto args = std::make_shared<SrwMapArgs>();
  auto* cmd = app.add_subcommand("srw-map", "draw SRW maps (paper Fig. 3) and Fieldscale before/after pictures");
  cmd->add_option("--sequence", args->sequence, "sequence folder (ASL layout)");
  cmd->add_option("--frame", args->frame, "cam0 frame index (default 0)");
  cmd->add_option("--raw", args->raw, "a single raw thermal image instead of a sequence");
  cmd->add_option("--bit-depth", args->bit_depth, "bit depth of --raw (default 14)")->check(CLI::Range(8, 16));
  cmd->add_option("--scale", args->scale, "panel scale (default 0.5)")->check(CLI::Range(0.05, 4.0));
  cmd->add_option("--config", args->config_file, "JSON with SRW options (configs/srw.json)");
  cmd->add_option("--out", args->out, "output PNG")->required();
  cmd->callback([action, args] {
    *action = [args]() -> int {
      require(args->sequence.empty() != args->raw.empty(), "give exactly one of --sequence DIR or --raw PNG",
              {"", 0, "--sequence"});
      return args->sequence.empty() ? run_raw(*args) : run_sequence(*args);
    };
  });
}

}  // namespace vti::cli
