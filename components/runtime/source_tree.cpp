#include "runtime/source_tree.hpp"

#include <cstdlib>

namespace safedoor {

std::string source_path(const std::string& relative) {
  const char* env = std::getenv("SAFEDOOR_SOURCE_DIR");
  const std::string root = env && *env ? env : SAFEDOOR_SOURCE_DIR;
  return relative.empty() ? root : root + "/" + relative;
}

}  // namespace safedoor
