#pragma once
// The matching module's configuration (configs/matching.json): which matcher, its options, the
// triangulation gates and the asynchronous queue.
#include <string>

#include "core/geometry/calibration.hpp"
#include "core/matching/async_matcher.hpp"
#include "core/matching/cpu_matcher.hpp"
#include "core/matching/triangulation.hpp"
#include "core/thermal/fieldscale.hpp"

namespace vti::matching {

struct MatchingOptions {
  std::string matcher = "cpu-ngf2";  // registry name
  std::string tir_camera = "cam3";   // the TIR camera matched against cam0 (RGB): the priors' pair
  CpuMatcherOptions cpu;            // used by the cpu-* matchers
  TriangulationOptions triangulation;
  RectifyOptions rectify;           // the cam0/cam3 rectified frame the CPU matcher works in
  AsyncMatcherOptions async;
  thermal::FieldscaleOptions fieldscale;  // the 8-bit TIR matching stream

  template <class V>
  void visit(V& v) {
    v.field("matcher", matcher, "matcher name in the registry (cpu-ngf2)");
    v.field("tir_camera", tir_camera, "calibration label of the TIR camera matched against cam0 (RGB)");
    v.section("cpu", cpu, "options of the built-in CPU matcher");
    v.section("triangulation", triangulation, "gates turning matches into priors or seeds");
    v.section("rectify", rectify, "rectification of the cam0/cam3 pair (focal policy, region)");
    v.section("async", async, "asynchronous worker");
    v.section("fieldscale", fieldscale, "Fieldscale for the thermal matching stream");
  }
};

/// Builds the configured matcher from `registry`. For cpu-* names the `cpu` section applies.
std::unique_ptr<Matcher> make_matcher(const MatcherRegistry& registry, const MatchingOptions& options);

/// The `rgb_camera` (cam0 unless the estimator's rig hosts on another RGB camera) / tir_camera
/// (TIR) pair of `calib`, rectified as configured, with the triangulation's depth range as the
/// search range. Throws naming the field when a camera is not in `calib`.
PairGeometry make_pair_geometry(const Calibration& calib, const MatchingOptions& options,
                                const std::string& rgb_camera = "cam0");

}  // namespace vti::matching
