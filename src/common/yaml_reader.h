// Internal: reads YAML scalars and lists with the file and field path in
// every error message.
#pragma once

#include <cmath>
#include <set>
#include <string>
#include <vector>

#include <yaml-cpp/yaml.h>

#include "vertebra/common/spatial.h"
#include "vertebra/common/status.h"

namespace vertebra::internal {

// A value from the input, shortened for messages (no 309-digit numbers).
inline std::string Clip(const std::string& s) { return s.size() > 40 ? s.substr(0, 37) + "..." : s; }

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
      return Error(field, "expected a number, got '" + Clip(n.Scalar()) + "'");
    }
    if (!std::isfinite(*out)) return Error(field, "must be finite, got '" + Clip(n.Scalar()) + "'");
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

namespace yaml_detail {

// Walks every mapping below `n`; a key given twice in one mapping is an error
// (yaml-cpp keeps both and operator[] silently returns the first). `budget`
// bounds the walk: aliases can make a small file a huge tree.
inline Status CheckDuplicates(const YamlReader& r, const YAML::Node& n, const std::string& where,
                              long* budget) {
  auto spend = [&]() -> Status {
    if (--*budget < 0)
      return r.Error(where.empty() ? "<top level>" : where, "too many nodes (aliases expand too far)");
    return Status::Ok();
  };
  VERTEBRA_RETURN_IF_ERROR(spend());
  if (n.IsMap()) {
    std::set<std::string> seen;
    for (const auto& kv : n) {
      std::string key = kv.first.IsScalar() ? kv.first.Scalar() : std::string("<non-scalar key>");
      const std::string field = where.empty() ? key : where + "." + key;
      if (kv.first.IsScalar() && !seen.insert(key).second) return r.Error(field, "key given twice");
      if (kv.second.IsMap() || kv.second.IsSequence()) {
        VERTEBRA_RETURN_IF_ERROR(CheckDuplicates(r, kv.second, field, budget));
      } else {
        VERTEBRA_RETURN_IF_ERROR(spend());
      }
    }
  } else if (n.IsSequence()) {
    std::size_t i = 0;
    for (const auto& c : n) {
      // Scalars (most of a height map) cost no path string.
      if (c.IsMap() || c.IsSequence()) {
        VERTEBRA_RETURN_IF_ERROR(CheckDuplicates(r, c, where + "[" + std::to_string(i) + "]", budget));
      } else {
        VERTEBRA_RETURN_IF_ERROR(spend());
      }
      ++i;
    }
  }
  return Status::Ok();
}

}  // namespace yaml_detail

// Parses `text` (read from `source`) into `root`. Syntax errors, keys given
// twice in one mapping and alias bombs are errors that name `source`.
inline Status LoadYaml(const std::string& text, const std::string& source, YAML::Node* root) {
  try {
    *root = YAML::Load(text);
  } catch (const YAML::Exception& e) {
    return InvalidArgument(source + ": not valid YAML: " + e.what());
  }
  long budget = 4000000;  // nodes visited (a height map of 2^20 samples has ~1.05e6)
  return yaml_detail::CheckDuplicates(YamlReader(source), *root, "", &budget);
}

}  // namespace vertebra::internal
