#pragma once
// What bench_matcher's subcommands share: the generated pairs with ground truth, the matcher's
// input for one of them, and the two figures that compare every candidate with the truth
// (bench_gates.cpp). Bench code: prints figures, asserts nothing.
#include <opencv2/core.hpp>
#include <string>
#include <vector>

#include "core/io/dataset.hpp"
#include "core/matching/matching_options.hpp"
#include "eval/matching/mutual_information.hpp"
#include "core/matching/types.hpp"
#include "core/thermal/fieldscale.hpp"

namespace vti::matching::bench {

/// The generated pairs with ground truth: cam0 depth frames that have both a cam0 and a
/// `tir_camera` image.
struct GtPair {
  ImageRecord depth;
  std::string rgb_path, tir_path;
};
std::vector<GtPair> gt_pairs(const io::Dataset& ds, const MatchingOptions& mo);

/// The matcher's input for one generated pair: RGB grey and the Fieldscale 8-bit TIR.
MatchRequest read_request(const GtPair& pair, thermal::Fieldscale& fs);

/// `gates`: every candidate's fate (both sides) against the GT disparity, the similarity at the
/// truth, and (csv_path) one CSV row per candidate past the search.
int run_gates(const std::string& seq, int every, const MatchingOptions& mo, const std::string& csv_path);

/// `costs`: windowed mutual information against the configured descriptor on the same RGB-side
/// candidates.
int run_costs(const std::string& seq, int every, const MatchingOptions& mo, const MutualInformationOptions& mio);

}  // namespace vti::matching::bench
