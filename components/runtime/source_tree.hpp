// Where the project's data files (models/, deployment/) are: $SAFEDOOR_SOURCE_DIR when set, else the
// source tree this library was built from.
#pragma once
#include <string>

namespace safedoor {

// `relative` (e.g. "models/lwr4plus.urdf") under the project's root.
std::string source_path(const std::string& relative);

}  // namespace safedoor
