#pragma once
// The fuzz targets: every reader of outside data, each fed one input. Shared by the libFuzzer
// programs (fuzz_main.cpp, scripts/fuzz) and the regression test that replays past findings
// (tests/io/test_fuzz_regressions.cpp). A vti::Error is the readers' promised answer to bad
// input and is caught; any other exception escapes and is a finding.
#include <cstddef>
#include <cstdint>
#include <map>
#include <string>

namespace vti::fuzz {

using Target = void (*)(const uint8_t* data, size_t size);

/// asl, kalibr, tum, config, png, exr.
const std::map<std::string, Target>& targets();

}  // namespace vti::fuzz
