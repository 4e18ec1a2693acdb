#include "core/common/source_dir.hpp"

namespace vti {

const std::string& source_dir() {
  static const std::string dir = VTI_SOURCE_DIR;
  return dir;
}

}  // namespace vti
