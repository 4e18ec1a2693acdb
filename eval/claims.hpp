#pragma once
// The paper's claims (../shared/FACTS.md, section J) as data, and the verdict of a run on each:
// computed from the results tree and the landscapes, never written by hand.
//
// A claim is a list of comparisons between cells; it is supported when every comparison is,
// refuted when any is, and cannot tell otherwise. A comparison cannot tell when a cell is not
// run, has no number for some seed (TF, IF, crash, timeout, n/a), or when the difference lies
// inside the run-to-run spread (several seeds: |difference| <= sqrt(sd_a^2 + sd_b^2)).
#include <string>
#include <vector>

#include "eval/cells.hpp"
#include "eval/landscape_results.hpp"
#include "eval/results.hpp"

namespace vti::eval {

enum class Verdict { kSupported, kRefuted, kCannotTell };
const char* to_string(Verdict verdict);  ///< "supported", "refuted", "cannot tell"

enum class CellSource { kRun, kLandscape };

/// A cell: a configuration's metric (kRun: name = config, quantity = "ate_trans_rmse_m", ...) or
/// a landscape curve's figure (kLandscape: name = curve, quantity = "half_width_deg", ...).
struct CellRef {
  CellSource source = CellSource::kRun;
  std::string name, quantity;
};

enum class Relation {
  kLess,                 ///< lhs lower than rhs (both need numbers)
  kBeats,                ///< lhs lower than rhs, or rhs failed (TF/IF/crash/timeout) where lhs has numbers
  kGreater,              ///< lhs higher than rhs
  kCompletesWhereFails,  ///< lhs finishes (every seed has a number) where rhs fails (TF/IF/crash/timeout)
  kHasBasin,             ///< the lhs curve has a basin at the truth (rhs unused)
};

struct Comparison {
  std::string sequence;
  CellRef lhs;
  Relation relation = Relation::kLess;
  CellRef rhs;
};

struct Claim {
  std::string id, text;
  std::vector<Comparison> comparisons;
};

/// The paper's claims, in its order.
const std::vector<Claim>& paper_claims();

struct ComparisonResult {
  Verdict verdict = Verdict::kCannotTell;
  std::string reason;  ///< why, in a few words
};

/// The verdict on `lhs relation rhs` from the two cells (rhs ignored for kHasBasin).
ComparisonResult judge(Relation relation, const CellStats& lhs, const CellStats& rhs);
/// kHasBasin over seeds: supported when every seed has a basin, refuted when none has.
ComparisonResult judge_basin(int seeds, int seeds_with_basin);
/// Any refuted -> refuted; all supported (and at least one) -> supported; else cannot tell.
Verdict combine(const std::vector<Verdict>& verdicts);

struct ClaimInputs {
  const ResultsSet& runs;
  const LandscapeSet& landscapes;
};

struct ClaimResult {
  const Claim* claim = nullptr;
  Verdict verdict = Verdict::kCannotTell;
  std::vector<ComparisonResult> comparisons;  ///< one per claim->comparisons
};

std::vector<ClaimResult> evaluate_claims(const std::vector<Claim>& claims, const ClaimInputs& inputs);

/// claims.md: per claim its verdict and a row per comparison with the paper's numbers beside
/// this run's.
std::string render_claims_markdown(const std::vector<ClaimResult>& results, const ClaimInputs& inputs);
/// claims_summary.md: one line per claim with its verdict.
std::string render_claims_summary(const std::vector<ClaimResult>& results);

}  // namespace vti::eval
