// Internal: reads YAML scalars and lists with the file and field path in
// every error message.
#pragma once

#include <cmath>
#include <string>
#include <vector>

#include <yaml-cpp/yaml.h>

#include "vertebra/common/spatial.h"
#include "vertebra/common/status.h"

namespace vertebra::internal {

class YamlReader {
 public:
  explicit YamlReader(std::string file) : file_(std::move(file)) {}

  Status Error(const std::string& field, const std::string& what) const {
    return InvalidArgument(file_ + ": field '" + field + "': " + what);
  }

  Status Double(const YAML::Node& n, const std::string& field, double* out) const {
    if (!n || !n.IsScalar()) return Error(field, "expected a number");
    try {
      *out = n.as<double>();
    } catch (const YAML::Exception&) {
      return Error(field, "expected a number, got '" + n.Scalar() + "'");
    }
    if (!std::isfinite(*out)) return Error(field, "must be finite, got '" + n.Scalar() + "'");
    return Status::Ok();
  }

  Status String(const YAML::Node& n, const std::string& field, std::string* out) const {
    if (!n || !n.IsScalar()) return Error(field, "expected a string");
    *out = n.Scalar();
    if (out->empty()) return Error(field, "must not be empty");
    return Status::Ok();
  }

  Status Strings(const YAML::Node& n, const std::string& field, std::vector<std::string>* out) const {
    if (!n || !n.IsSequence()) return Error(field, "expected a list of names");
    out->clear();
    for (std::size_t i = 0; i < n.size(); ++i) {
      std::string s;
      VERTEBRA_RETURN_IF_ERROR(String(n[i], field + "[" + std::to_string(i) + "]", &s));
      out->push_back(s);
    }
    return Status::Ok();
  }

  Status Doubles(const YAML::Node& n, const std::string& field, std::vector<double>* out) const {
    if (!n || !n.IsSequence()) return Error(field, "expected a list of numbers");
    out->clear();
    for (std::size_t i = 0; i < n.size(); ++i) {
      double v;
      VERTEBRA_RETURN_IF_ERROR(Double(n[i], field + "[" + std::to_string(i) + "]", &v));
      out->push_back(v);
    }
    return Status::Ok();
  }

  Status Vector3(const YAML::Node& n, const std::string& field, Vec3* out) const {
    std::vector<double> v;
    VERTEBRA_RETURN_IF_ERROR(Doubles(n, field, &v));
    if (v.size() != 3) return Error(field, "expected 3 numbers, got " + std::to_string(v.size()));
    *out = Vec3(v[0], v[1], v[2]);
    return Status::Ok();
  }

 private:
  std::string file_;
};

// Rejects keys of `map` that are not in `allowed`.
inline Status CheckKeys(const YamlReader& r, const YAML::Node& map, const std::string& where,
                        const std::vector<std::string>& allowed) {
  for (const auto& kv : map) {
    if (!kv.first.IsScalar())
      return r.Error(where.empty() ? "<top level>" : where, "keys must be plain names, not lists or mappings");
    const std::string key = kv.first.as<std::string>();
    bool ok = false;
    for (const auto& a : allowed) ok = ok || key == a;
    if (!ok) {
      std::string list;
      for (const auto& a : allowed) list += (list.empty() ? "" : ", ") + a;
      return r.Error(where.empty() ? key : where + "." + key, "unknown key (expected one of: " + list + ")");
    }
  }
  return Status::Ok();
}

}  // namespace vertebra::internal
