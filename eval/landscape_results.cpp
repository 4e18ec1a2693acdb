#include "eval/landscape_results.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>
#include <set>

#include "core/common/error.hpp"
#include "core/config/config.hpp"
#include "eval/groups.hpp"
#include "eval/seeds.hpp"

namespace fs = std::filesystem;

namespace vti::eval {

namespace {
const std::vector<std::string>& curve_order() {
  static const std::vector<std::string> c{"rgb", "tir", "naive", "srw"};
  return c;
}

std::optional<double> number_or_null(const nlohmann::json& j, const char* key, const std::string& file,
                                     const std::string& curve) {
  auto it = j.find(key);
  if (it == j.end() || it->is_null()) return std::nullopt;
  if (!it->is_number()) throw Error("expected a number or null", {file, 0, "curves." + curve + "." + key});
  return it->get<double>();
}

std::optional<double> quantity_of(const CurveSummary& c, const std::string& q) {
  if (q == "half_width_deg") return c.half_width_deg;
  if (q == "curvature") return c.curvature;
  if (q == "argmin_deg") return c.argmin_deg;
  if (q == "depth") return c.depth;
  throw Error("unknown landscape quantity '" + q + "'");
}
}  // namespace

bool has_basin(const CurveSummary& c) {
  return c.bounded && c.argmin_deg && c.half_width_deg && std::abs(*c.argmin_deg) < 0.5 * *c.half_width_deg;
}

std::vector<const LandscapeRecord*> LandscapeSet::find_all(const std::string& sequence) const {
  std::vector<const LandscapeRecord*> out;
  for (const auto& r : records)
    if (r.sequence == sequence) out.push_back(&r);
  return out;
}

std::vector<std::string> LandscapeSet::sequences() const {
  std::set<std::string> s;
  for (const auto& r : records) s.insert(r.sequence);
  std::vector<std::string> out(s.begin(), s.end());
  std::stable_sort(out.begin(), out.end(),
                   [](const std::string& a, const std::string& b) { return sequence_rank(a) < sequence_rank(b); });
  return out;
}

LandscapeSet gather_landscapes(const std::string& dir) {
  LandscapeSet set;
  if (!fs::is_directory(dir)) return set;
  std::vector<fs::path> folders;
  for (const auto& e : fs::directory_iterator(dir))
    if (e.is_directory() && e.path().filename().string()[0] != '.') folders.push_back(e.path());
  std::sort(folders.begin(), folders.end());
  for (const auto& f : folders) {
    const std::string file = (f / "landscape.json").string();
    if (!fs::exists(file)) {
      set.warnings.push_back("missing landscape.json: " + file);
      continue;
    }
    try {
      const auto j = config::read_json_file(file);
      require(j.is_object() && j.contains("curves") && j["curves"].is_object(), "expected an object", {file, 0, "curves"});
      LandscapeRecord r;
      const SeededName name = split_seeded_name(f.filename().string());
      r.sequence = name.sequence;
      r.seed = name.seed;
      r.dir = f.string();
      for (const auto& curve : curve_order()) {
        if (!j["curves"].contains(curve)) continue;
        const auto& c = j["curves"][curve];
        require(c.is_object(), "expected an object", {file, 0, "curves." + curve});
        CurveSummary s;
        s.argmin_deg = number_or_null(c, "argmin_deg", file, curve);
        s.curvature = number_or_null(c, "curvature", file, curve);
        s.half_width_deg = number_or_null(c, "half_width_deg", file, curve);
        s.depth = number_or_null(c, "depth", file, curve);
        s.bounded = c.value("bounded", false);
        r.curves[curve] = s;
      }
      set.records.push_back(std::move(r));
    } catch (const Error& e) {
      set.warnings.push_back("malformed landscape.json: " + std::string(e.what()));
    }
  }
  return set;
}

CellStats landscape_cell(const LandscapeSet& set, const std::string& sequence, const std::string& curve,
                         const std::string& quantity) {
  std::vector<double> values;
  const auto records = set.find_all(sequence);
  int n = 0;
  for (const LandscapeRecord* r : records) {
    ++n;
    auto it = r->curves.find(curve);
    if (it == r->curves.end()) continue;
    const auto v = quantity_of(it->second, quantity);
    if (v && std::isfinite(*v)) values.push_back(*v);
  }
  CellStats c = summarise_values(std::move(values));
  c.n_runs = n;
  c.failures.assign(static_cast<size_t>(n) - c.values.size(), RunStatus::kNotAvailable);
  return c;
}

std::string render_landscape_markdown(const LandscapeSet& set, int precision) {
  std::string out = "## Residual landscapes (yaw sweep)\n\n";
  if (set.records.empty()) return out + "(no landscapes in this run)\n";
  out += "| Sequence | Curve | Basin width (deg) | Curvature (1/deg^2) | Argmin (deg) | Depth | Basin at truth |\n"
         "|---|---|---:|---:|---:|---:|---|\n";
  for (const auto& seq : set.sequences()) {
    bool first = true;
    for (const auto& curve : curve_order()) {
      out += "| " + (first ? "**" + seq + "**" : std::string()) + " | " + curve + " |";
      first = false;
      for (const char* q : {"half_width_deg", "curvature", "argmin_deg", "depth"})
        out += " " + cell_text(landscape_cell(set, seq, curve, q), precision, CellMarkup::kMarkdown) + " |";
      int basins = 0, total = 0;
      for (const LandscapeRecord* r : set.find_all(seq)) {
        ++total;
        auto it = r->curves.find(curve);
        basins += it != r->curves.end() && has_basin(it->second) ? 1 : 0;
      }
      out += fmt::format(" {} |\n", total == 1 ? (basins ? "yes" : "no") : fmt::format("{}/{} seeds", basins, total));
    }
  }
  out += "\nBasin width: full width at half height of the max-normalised curve; 'basin at truth': the half "
         "height is crossed on both sides and the minimum lies within half the width of zero yaw. Several "
         "seeds: mean ± sample standard deviation.\n";
  return out;
}

bool write_landscape_figure(const LandscapeSet& set, const std::string& path) {
  std::vector<cv::Mat> panels;
  for (const auto& seq : set.sequences())
    for (const LandscapeRecord* r : set.find_all(seq)) {
      if (r->seed != kDefaultSeed) continue;
      const cv::Mat img = cv::imread((fs::path(r->dir) / "landscape.png").string(), cv::IMREAD_COLOR);
      if (!img.empty()) panels.push_back(img);
    }
  if (panels.empty()) return false;
  const int w = panels[0].cols, h = panels[0].rows;
  const int cols = panels.size() > 1 ? 2 : 1;
  const int rows = static_cast<int>((panels.size() + cols - 1) / cols);
  cv::Mat canvas(rows * h, cols * w, CV_8UC3, cv::Scalar(255, 255, 255));
  for (size_t i = 0; i < panels.size(); ++i) {
    cv::Mat p = panels[i];
    if (p.cols != w || p.rows != h) continue;  // a panel of another size is left out, not stretched
    p.copyTo(canvas(cv::Rect(static_cast<int>(i % cols) * w, static_cast<int>(i / cols) * h, w, h)));
  }
  require(cv::imwrite(path, canvas), "cannot write the landscape figure", {path});
  return true;
}

}  // namespace vti::eval
