// Checks every number of a JSON document before it is written: nlohmann::json
// dumps NaN and Inf as `null`, which a reader would take for a missing value.
// Writers call CheckFiniteJson() and fail with the returned error instead.
#pragma once

#include <charconv>
#include <cmath>
#include <string>

#include <nlohmann/json.hpp>

#include "vertebra/common/status.h"

namespace vertebra {

// Shortest decimal that reads back to v ("1e+308", "nan", "inf").
inline std::string ShortestDecimal(double v) {
  if (std::isnan(v)) return "nan";
  if (std::isinf(v)) return v > 0 ? "inf" : "-inf";
  char buf[32];
  const auto r = std::to_chars(buf, buf + sizeof(buf), v);
  return std::string(buf, r.ptr);
}

namespace finite_json_detail {
inline bool FirstNonFinite(const nlohmann::json& j, const std::string& path, std::string* where, double* value) {
  if (j.is_number_float()) {
    const double v = j.get<double>();
    if (std::isfinite(v)) return false;
    *where = path.empty() ? "<root>" : path;
    *value = v;
    return true;
  }
  if (j.is_object()) {
    for (auto it = j.begin(); it != j.end(); ++it)
      if (FirstNonFinite(it.value(), path.empty() ? it.key() : path + "." + it.key(), where, value)) return true;
  } else if (j.is_array()) {
    for (std::size_t i = 0; i < j.size(); ++i)
      if (FirstNonFinite(j[i], path + "[" + std::to_string(i) + "]", where, value)) return true;
  }
  return false;
}
}  // namespace finite_json_detail

// Ok, or InvalidArgument "<what>: refusing to write field 'a.b[3]' = nan".
inline Status CheckFiniteJson(const nlohmann::json& j, const std::string& what) {
  std::string where;
  double v = 0.0;
  if (finite_json_detail::FirstNonFinite(j, "", &where, &v))
    return InvalidArgument(what + ": refusing to write field '" + where + "' = " + ShortestDecimal(v) +
                           " (not a finite number)");
  return Status::Ok();
}

}  // namespace vertebra
