#include "eval/claims.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>

#include "core/common/error.hpp"
#include "eval/groups.hpp"
#include "eval/paper_results.hpp"
#include "eval/tables.hpp"

namespace vti::eval {

const char* to_string(Verdict v) {
  switch (v) {
    case Verdict::kSupported: return "supported";
    case Verdict::kRefuted: return "refuted";
    case Verdict::kCannotTell: break;
  }
  return "cannot tell";
}

namespace {

CellRef run(const std::string& config, const std::string& metric) { return {CellSource::kRun, config, metric}; }
CellRef curve(const std::string& name, const std::string& quantity) {
  return {CellSource::kLandscape, name, quantity};
}

const char* kAteT = "ate_trans_rmse_m";
const char* kAteR = "ate_rot_rmse_deg";

std::vector<std::string> paper_baselines() {
  return {"dmvio-mono-rgb",         "vins-fusion-stereo-rgb", "orbslam3-stereo-rgb", "okvis2-stereo-rgb",
          "vins-fusion-stereo-tir", "orbslam3-stereo-tir",    "okvis2-stereo-tir",   "rovtio-rgb-tir"};
}
std::vector<std::string> rgb_stereo_baselines() {
  return {"vins-fusion-stereo-rgb", "orbslam3-stereo-rgb", "okvis2-stereo-rgb"};
}

Claim best_ate_trans(const std::string& id, const std::string& seq) {
  Claim c{id, "Cross-spectral is best in ATE translation on " + seq + " (against the paper's baselines)", {}};
  for (const auto& b : paper_baselines()) c.comparisons.push_back({seq, run("cross", kAteT), Relation::kBeats, run(b, kAteT)});
  return c;
}

Claim srw_lowers_ate(const std::string& id, const std::string& seq) {
  Claim c{id, "SRW lowers ATE (translation and rotation) on " + seq + " (Table V)", {}};
  for (const char* m : {kAteT, kAteR})
    c.comparisons.push_back({seq, run("cross", m), Relation::kLess, run("cross-no-srw", m)});
  return c;
}

bool is_real_failure(RunStatus s) { return s != RunStatus::kOk && s != RunStatus::kNotAvailable; }

/// Every seed failed for real (not n/a).
bool all_failed(const CellStats& c) {
  return c.n_runs > 0 && c.values.empty() &&
         std::all_of(c.failures.begin(), c.failures.end(), is_real_failure);
}

std::string describe_failures(const CellStats& c) {
  if (c.not_run()) return "not run";
  return cell_text(c, 3, CellMarkup::kPlain);
}

ComparisonResult less_than(const CellStats& a, const CellStats& b) {
  const double d = b.mean - a.mean;
  const bool seeds = a.several() || b.several();
  const double spread = std::sqrt(a.sd * a.sd + b.sd * b.sd);
  if (seeds && std::abs(d) <= spread)
    return {Verdict::kCannotTell, fmt::format("difference {:.3g} inside the run-to-run spread {:.3g}", d, spread)};
  if (d == 0) return {Verdict::kCannotTell, "equal"};
  const std::string note = seeds ? fmt::format(" (spread {:.3g})", spread) : " (one seed: spread unknown)";
  return {d > 0 ? Verdict::kSupported : Verdict::kRefuted, fmt::format("difference {:.3g}", d) + note};
}

}  // namespace

const std::vector<Claim>& paper_claims() {
  static const std::vector<Claim> claims = [] {
    std::vector<Claim> v;
    Claim day{"day-out-beats-rgb-stereo",
              "Cross-spectral beats every RGB stereo baseline on DAY-OUT in ATE (no spectral redundancy needed)",
              {}};
    for (const auto& b : rgb_stereo_baselines())
      for (const char* m : {kAteT, kAteR}) day.comparisons.push_back({"DAY-OUT", run("cross", m), Relation::kBeats, run(b, m)});
    v.push_back(day);
    v.push_back(best_ate_trans("best-ate-night-out", "NIGHT-OUT"));
    v.push_back(best_ate_trans("best-ate-glare-out", "GLARE-OUT"));
    v.push_back(best_ate_trans("best-ate-inout-trans", "INOUT-TRANS"));
    v.push_back(srw_lowers_ate("srw-lowers-ate-day-out", "DAY-OUT"));
    v.push_back(srw_lowers_ate("srw-lowers-ate-glare-out", "GLARE-OUT"));
    Claim completes{"completes-tir-noise-in",
                    "Cross-spectral completes TIR-NOISE-IN where thermal stereo baselines fail (ORB-SLAM3 and OKVIS2 "
                    "with TIR in the paper)",
                    {}};
    for (const char* b : {"orbslam3-stereo-tir", "okvis2-stereo-tir"})
      completes.comparisons.push_back(
          {"TIR-NOISE-IN", run("cross", kAteT), Relation::kCompletesWhereFails, run(b, kAteT)});
    v.push_back(completes);
    Claim rgb_there{"rgb-stereo-better-tir-noise-in", "RGB stereo baselines are more accurate than cross-spectral on "
                                                      "TIR-NOISE-IN (ATE translation)",
                    {}};
    for (const auto& b : rgb_stereo_baselines())
      rgb_there.comparisons.push_back({"TIR-NOISE-IN", run(b, kAteT), Relation::kLess, run("cross", kAteT)});
    v.push_back(rgb_there);
    v.push_back({"basin-sharper-day-out",
                 "The RGB-TIR (SRW) residual basin is sharper than RGB-only in nominal conditions (DAY-OUT): "
                 "narrower and more curved",
                 {{"DAY-OUT", curve("srw", "half_width_deg"), Relation::kLess, curve("rgb", "half_width_deg")},
                  {"DAY-OUT", curve("srw", "curvature"), Relation::kGreater, curve("rgb", "curvature")}}});
    Claim keeps{"srw-keeps-basin",
                "SRW keeps a basin when one modality degrades (NIGHT-OUT, GLARE-OUT, TIR-NOISE-IN): a basin at "
                "the truth, narrower than naive fusion's",
                {}};
    for (const char* seq : {"NIGHT-OUT", "GLARE-OUT", "TIR-NOISE-IN"}) {
      keeps.comparisons.push_back({seq, curve("srw", "half_width_deg"), Relation::kHasBasin, {}});
      keeps.comparisons.push_back(
          {seq, curve("srw", "half_width_deg"), Relation::kLess, curve("naive", "half_width_deg")});
    }
    v.push_back(keeps);
    return v;
  }();
  return claims;
}

ComparisonResult judge(Relation relation, const CellStats& a, const CellStats& b) {
  switch (relation) {
    case Relation::kHasBasin:
      throw Error("judge: kHasBasin is judged per seed (judge_basin)");
    case Relation::kCompletesWhereFails: {
      if (a.not_run() || b.not_run()) return {Verdict::kCannotTell, "not run"};
      if (all_failed(a)) return {Verdict::kRefuted, "it failed itself: " + describe_failures(a)};
      if (!a.complete()) return {Verdict::kCannotTell, "not every seed has a result: " + describe_failures(a)};
      if (b.complete()) return {Verdict::kRefuted, "the other completes too"};
      if (all_failed(b)) return {Verdict::kSupported, "the other failed: " + describe_failures(b)};
      return {Verdict::kCannotTell, "the other has no verdict: " + describe_failures(b)};
    }
    case Relation::kBeats:
      if (a.complete() && all_failed(b)) return {Verdict::kSupported, "the other failed: " + describe_failures(b)};
      [[fallthrough]];
    case Relation::kLess:
    case Relation::kGreater: {
      if (a.not_run() || b.not_run()) return {Verdict::kCannotTell, "not run"};
      if (!a.complete() || !b.complete())
        return {Verdict::kCannotTell, "no number: " + describe_failures(a) + " vs " + describe_failures(b)};
      return relation == Relation::kGreater ? less_than(b, a) : less_than(a, b);
    }
  }
  return {Verdict::kCannotTell, "?"};
}

ComparisonResult judge_basin(int seeds, int with_basin) {
  if (seeds == 0) return {Verdict::kCannotTell, "no landscape"};
  const std::string n = fmt::format("{}/{} seed(s) with a basin at the truth", with_basin, seeds);
  if (with_basin == seeds) return {Verdict::kSupported, n};
  if (with_basin == 0) return {Verdict::kRefuted, n};
  return {Verdict::kCannotTell, n};
}

Verdict combine(const std::vector<Verdict>& v) {
  if (v.empty()) return Verdict::kCannotTell;
  if (std::find(v.begin(), v.end(), Verdict::kRefuted) != v.end()) return Verdict::kRefuted;
  if (std::all_of(v.begin(), v.end(), [](Verdict x) { return x == Verdict::kSupported; })) return Verdict::kSupported;
  return Verdict::kCannotTell;
}

namespace {

double RunRecord::*field_of(const std::string& key) {
  for (const auto& m : metric_rows())
    if (key == m.key) return m.field;
  throw Error("unknown metric '" + key + "'");
}

CellStats lookup(const ClaimInputs& in, const std::string& seq, const CellRef& ref) {
  if (ref.source == CellSource::kRun) return cell_stats(in.runs, ref.name, seq, field_of(ref.quantity));
  return landscape_cell(in.landscapes, seq, ref.name, ref.quantity);
}

ComparisonResult judge_comparison(const ClaimInputs& in, const Comparison& c) {
  if (c.relation == Relation::kHasBasin) {
    int n = 0, basins = 0;
    for (const LandscapeRecord* r : in.landscapes.find_all(c.sequence)) {
      ++n;
      auto it = r->curves.find(c.lhs.name);
      basins += it != r->curves.end() && has_basin(it->second) ? 1 : 0;
    }
    return judge_basin(n, basins);
  }
  return judge(c.relation, lookup(in, c.sequence, c.lhs), lookup(in, c.sequence, c.rhs));
}

}  // namespace

std::vector<ClaimResult> evaluate_claims(const std::vector<Claim>& claims, const ClaimInputs& inputs) {
  std::vector<ClaimResult> out;
  for (const auto& claim : claims) {
    ClaimResult r;
    r.claim = &claim;
    std::vector<Verdict> verdicts;
    for (const auto& c : claim.comparisons) {
      r.comparisons.push_back(judge_comparison(inputs, c));
      verdicts.push_back(r.comparisons.back().verdict);
    }
    r.verdict = combine(verdicts);
    out.push_back(std::move(r));
  }
  return out;
}

namespace {

std::string cell_name(const CellRef& ref) {
  if (ref.source == CellSource::kLandscape) {
    const char* q = ref.quantity == "half_width_deg" ? "basin width (deg)"
                    : ref.quantity == "curvature"    ? "curvature (1/deg^2)"
                                                     : ref.quantity.c_str();
    return ref.name + " curve, " + q;
  }
  const ConfigEntry e = GroupRegistry::defaults().lookup(ref.name);
  std::string metric = ref.quantity;
  for (const auto& m : metric_rows())
    if (ref.quantity == m.key) metric = m.name;
  return e.label + " [" + e.group + "], " + metric;
}

const char* relation_symbol(Relation r) {
  switch (r) {
    case Relation::kLess: return "<";
    case Relation::kBeats: return "beats";
    case Relation::kGreater: return ">";
    case Relation::kCompletesWhereFails: return "completes where fails";
    case Relation::kHasBasin: return "has a basin";
  }
  return "?";
}

std::string paper_text(const CellRef& ref, const std::string& seq) {
  if (ref.source == CellSource::kLandscape) return "figure only";
  const auto p = paper_cell(ref.name, seq);
  return p ? p->text(ref.quantity) : "-";
}

std::string verdict_mark(Verdict v) {
  switch (v) {
    case Verdict::kSupported: return "**supported**";
    case Verdict::kRefuted: return "**refuted**";
    case Verdict::kCannotTell: break;
  }
  return "cannot tell";
}

}  // namespace

std::string render_claims_markdown(const std::vector<ClaimResult>& results, const ClaimInputs& in) {
  std::string out =
      "# The paper's claims against this run\n\n"
      "Computed by `vti tables` from the results tree and the landscapes; the paper's numbers are its "
      "Tables II-V on real data (ours are synthetic sequences, so numbers differ in scale; the verdict is on "
      "the comparison). A claim is supported when every comparison is, refuted when any is, cannot tell "
      "otherwise. A comparison cannot tell when a cell is not run, has no number (TF, IF, crash, timeout, "
      "n/a) or the difference lies inside the run-to-run spread sqrt(sd_a^2 + sd_b^2) over seeds. 'beats' "
      "also holds when the other method failed (TF/IF/crash/timeout) on every seed.\n\n";
  for (const auto& r : results) {
    out += "## " + r.claim->id + ": " + to_string(r.verdict) + "\n\n" + r.claim->text + "\n\n";
    out += "| Sequence | Cell | Relation | Other cell | Paper | This run | Verdict | Why |\n"
           "|---|---|---|---|---|---|---|---|\n";
    for (size_t i = 0; i < r.claim->comparisons.size(); ++i) {
      const Comparison& c = r.claim->comparisons[i];
      const ComparisonResult& v = r.comparisons[i];
      std::string paper, ours, other;
      if (c.relation == Relation::kHasBasin) {
        paper = "figure only";
        ours = v.reason;
        other = "-";
      } else {
        const auto text = [&](const CellRef& ref) {
          const CellStats s = lookup(in, c.sequence, ref);
          return cell_text(s, 3, CellMarkup::kMarkdown);
        };
        paper = paper_text(c.lhs, c.sequence) + " vs " + paper_text(c.rhs, c.sequence);
        ours = text(c.lhs) + " vs " + text(c.rhs);
        other = cell_name(c.rhs);
      }
      out += "| " + c.sequence + " | " + cell_name(c.lhs) + " | " + relation_symbol(c.relation) + " | " + other +
             " | " + paper + " | " + ours + " | " + verdict_mark(v.verdict) + " | " + v.reason + " |\n";
    }
    out += "\n";
  }
  return out;
}

std::string render_claims_summary(const std::vector<ClaimResult>& results) {
  int counts[3] = {0, 0, 0};
  for (const auto& r : results) ++counts[static_cast<int>(r.verdict)];
  std::string out = fmt::format("Paper claims on this run: {} supported, {} refuted, {} cannot tell "
                                "(details: claims.md).\n\n",
                                counts[0], counts[1], counts[2]);
  for (const auto& r : results) out += "- " + std::string(to_string(r.verdict)) + ": " + r.claim->text + "\n";
  return out;
}

}  // namespace vti::eval
