#pragma once
// The checkout this build was configured from: where configs/, results/ and sequences/ live by
// default. Defined in one translation unit so that moving the checkout recompiles only that one.
#include <string>

namespace vti {

const std::string& source_dir();

}  // namespace vti
