#include "common/input_error.h"

namespace uvms {

std::string FormatInputError(const std::string& file, const std::string& json_path,
                             const std::string& value, const std::string& expected) {
  return file + ": " + (json_path.empty() ? "/" : json_path) + ": " + value + ": expected " +
         expected;
}

}  // namespace uvms
