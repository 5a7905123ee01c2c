// Internal: typed access to nlohmann::json fields with the source (file name)
// and the JSON field path in every error message, e.g.
//   "plan.json: field 'base_position.nodes[3]': expected 6 numbers".
// Used by plan_io.cpp (and meant for report.json). Never throws on wrong types.
#pragma once

#include <charconv>
#include <initializer_list>
#include <cmath>
#include <string>
#include <utility>
#include <vector>

#include <nlohmann/json.hpp>

#include "vertebra/common/status.h"

namespace vertebra::internal {

using json = nlohmann::json;

// Shortest decimal that parses back to v (locale-independent).
inline std::string Num(double v) {
  char buf[32];
  const auto r = std::to_chars(buf, buf + sizeof(buf), v);
  return std::string(buf, r.ptr);
}

inline std::string Index(const std::string& path, size_t i) { return path + "[" + std::to_string(i) + "]"; }
inline std::string Join(const std::string& path, const std::string& key) {
  return path.empty() ? key : path + "." + key;
}

// A short rendering of a JSON value for "got ..." in messages.
inline std::string Describe(const json& v) {
  if (v.is_number_float()) return Num(v.get<double>());
  if (v.is_object()) return "an object";
  if (v.is_array()) return "an array of " + std::to_string(v.size());
  std::string s = v.dump(-1, ' ', false, json::error_handler_t::replace);
  return s.size() > 40 ? s.substr(0, 37) + "..." : s;
}

// Typed access to JSON fields; every error names `source` and the field path.
class JsonReader {
 public:
  explicit JsonReader(std::string source) : source_(std::move(source)) {}

  Status Error(const std::string& field, const std::string& what) const {
    return InvalidArgument(source_ + ": field '" + field + "': " + what);
  }
  const std::string& source() const { return source_; }

  // obj[key]; `path` is obj's own path ("" for the root).
  Status Get(const json& obj, const std::string& path, const char* key, const json** out) const {
    if (!obj.is_object()) return Error(path, "expected an object, got " + Describe(obj));
    const auto it = obj.find(key);
    if (it == obj.end()) return InvalidArgument(source_ + ": missing field '" + Join(path, key) + "'");
    *out = &*it;
    return Status::Ok();
  }

  Status Number(const json& v, const std::string& path, double* out) const {
    if (!v.is_number()) return Error(path, "expected a number, got " + Describe(v));
    *out = v.get<double>();
    if (!std::isfinite(*out)) return Error(path, "expected a finite number, got " + Num(*out));
    return Status::Ok();
  }

  Status Positive(const json& obj, const std::string& path, const char* key, double* out) const {
    const json* v = nullptr;
    VERTEBRA_RETURN_IF_ERROR(Get(obj, path, key, &v));
    VERTEBRA_RETURN_IF_ERROR(Number(*v, Join(path, key), out));
    if (!(*out > 0.0)) return Error(Join(path, key), "expected > 0, got " + Num(*out));
    return Status::Ok();
  }

  Status Integer(const json& obj, const std::string& path, const char* key, int lo, int hi,
                 int* out) const {
    const json* v = nullptr;
    VERTEBRA_RETURN_IF_ERROR(Get(obj, path, key, &v));
    const std::string field = Join(path, key);
    if (!v->is_number_integer()) return Error(field, "expected an integer, got " + Describe(*v));
    const auto i = v->get<long long>();
    if (i < lo || i > hi)
      return Error(field, "expected an integer in [" + std::to_string(lo) + ", " +
                              std::to_string(hi) + "], got " + std::to_string(i));
    *out = static_cast<int>(i);
    return Status::Ok();
  }

  Status Bool(const json& obj, const std::string& path, const char* key, bool* out) const {
    const json* v = nullptr;
    VERTEBRA_RETURN_IF_ERROR(Get(obj, path, key, &v));
    if (!v->is_boolean()) return Error(Join(path, key), "expected true or false, got " + Describe(*v));
    *out = v->get<bool>();
    return Status::Ok();
  }

  Status String(const json& obj, const std::string& path, const char* key, std::string* out) const {
    const json* v = nullptr;
    VERTEBRA_RETURN_IF_ERROR(Get(obj, path, key, &v));
    if (!v->is_string()) return Error(Join(path, key), "expected a string, got " + Describe(*v));
    *out = v->get<std::string>();
    return Status::Ok();
  }

  // An array of finite numbers; `expected` < 0 accepts any length.
  Status Numbers(const json& v, const std::string& path, long expected, std::vector<double>* out) const {
    const std::string want =
        expected < 0 ? std::string("an array of numbers") : std::to_string(expected) + " numbers";
    if (!v.is_array()) return Error(path, "expected " + want + ", got " + Describe(v));
    if (expected >= 0 && v.size() != static_cast<size_t>(expected))
      return Error(path, "expected " + want + ", got " + std::to_string(v.size()));
    out->resize(v.size());
    for (size_t i = 0; i < v.size(); ++i) VERTEBRA_RETURN_IF_ERROR(Number(v[i], Index(path, i), &(*out)[i]));
    return Status::Ok();
  }

  // Every |v[i]| <= bound.
  Status Bounded(const std::vector<double>& v, const std::string& path, double bound) const {
    for (size_t i = 0; i < v.size(); ++i)
      if (!(std::abs(v[i]) <= bound))
        return Error(Index(path, i), Num(v[i]) + " is outside [-" + Num(bound) + ", " + Num(bound) + "]");
    return Status::Ok();
  }

  // Rejects keys of the object `obj` (at `path`) not in `allowed`.
  Status Keys(const json& obj, const std::string& path, std::initializer_list<const char*> allowed) const {
    if (!obj.is_object()) return Error(path.empty() ? "<root>" : path, "expected an object, got " + Describe(obj));
    for (auto it = obj.begin(); it != obj.end(); ++it) {
      bool ok = false;
      for (const char* a : allowed) ok = ok || it.key() == a;
      if (!ok) {
        std::string list;
        for (const char* a : allowed) list += (list.empty() ? "" : ", ") + std::string(a);
        const std::string k = it.key().size() > 40 ? it.key().substr(0, 37) + "..." : it.key();
        return Error(Join(path, k), "unknown key (expected one of: " + list + ")");
      }
    }
    return Status::Ok();
  }

  // An array of `count` items; `what` names them in the message ("nodes").
  Status Array(const json& v, const std::string& path, size_t count, const std::string& what,
               const std::string& why) const {
    if (!v.is_array()) return Error(path, "expected an array of " + what + ", got " + Describe(v));
    if (v.size() != count)
      return Error(path, "expected " + std::to_string(count) + " " + what + why + ", got " +
                             std::to_string(v.size()));
    return Status::Ok();
  }

 private:
  std::string source_;
};

}  // namespace vertebra::internal
