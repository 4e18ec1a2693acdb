// One libFuzzer program per target: VTI_FUZZ_TARGET names it (fuzz/CMakeLists.txt).
#include "fuzz/targets.hpp"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  static const vti::fuzz::Target target = vti::fuzz::targets().at(VTI_FUZZ_TARGET);
  target(data, size);
  return 0;
}
