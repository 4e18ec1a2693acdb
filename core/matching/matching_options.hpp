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
  std::string matcher = "cpu-ngf2";  // registry name; see core/matching/README.md for the choice
  std::string tir_camera = "cam3";   // the TIR camera matched against cam0 (RGB): the priors' pair
  std::string second_view_camera = "cam2";  // the CPU matcher's second view (cpu.second_view): TIR or RGB
  CpuMatcherOptions cpu;            // used by the cpu-* matchers (descriptor follows the name)
  TriangulationOptions triangulation;
  RectifyOptions rectify;           // the cam0/cam3 rectified frame the CPU matcher works in
  AsyncMatcherOptions async;
  thermal::FieldscaleOptions fieldscale;  // the 8-bit TIR matching stream

  template <class V>
  void visit(V& v) {
    v.field("matcher", matcher, "matcher name in the registry (cpu-goh, cpu-ngf, cpu-ngf2, cpu-lss, cpu-dasc)");
    v.field("tir_camera", tir_camera, "calibration label of the TIR camera matched against cam0 (RGB)");
    v.field("second_view_camera", second_view_camera, "calibration label of the second view's camera (cpu.second_view): the other TIR camera (cam2) or an RGB one (cam1)");
    v.section("cpu", cpu, "options of the built-in CPU matcher");
    v.section("triangulation", triangulation, "gates turning matches into priors or seeds");
    v.section("rectify", rectify, "rectification of the cam0/cam3 pair (focal policy, region)");
    v.section("async", async, "asynchronous worker");
    v.section("fieldscale", fieldscale, "Fieldscale for the thermal matching stream");
  }
};

/// Builds the configured matcher from `registry`. For cpu-* names the `cpu` section applies
/// (its descriptor is taken from the name).
std::unique_ptr<Matcher> make_matcher(const MatcherRegistry& registry, const MatchingOptions& options);

/// The cam0 (RGB) / tir_camera (TIR) pair of `calib`, rectified as configured, with the
/// triangulation's depth range as the search range; with cpu.second_view, the cam0 /
/// second_view_camera pair too. Throws naming the field when a camera is not in `calib`.
PairGeometry make_pair_geometry(const Calibration& calib, const MatchingOptions& options);

}  // namespace vti::matching
