// The numbers of a JSON array as floats, for the detector-file readers. Plain C++ +
// nlohmann_json.
#ifndef TRANSMOMO_FORMATS_JSON_NUMBERS_H_
#define TRANSMOMO_FORMATS_JSON_NUMBERS_H_

#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "absl/status/statusor.h"
#include "absl/strings/str_cat.h"

namespace transmomo::formats {

// `array`'s elements (an array), each a number; INVALID_ARGUMENT "WHERE: KEY[n] is not a
// number" otherwise.
inline absl::StatusOr<std::vector<float>> JsonNumbers(const nlohmann::json& array,
                                                      const std::string& where,
                                                      const std::string& key) {
  std::vector<float> out(array.size());
  for (size_t n = 0; n < array.size(); ++n) {
    if (!array[n].is_number()) {
      return absl::InvalidArgumentError(
          absl::StrCat(where, ": ", key, "[", n, "] is not a number"));
    }
    out[n] = array[n].get<float>();
  }
  return out;
}

}  // namespace transmomo::formats

#endif  // TRANSMOMO_FORMATS_JSON_NUMBERS_H_
