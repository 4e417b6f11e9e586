#pragma once
// JSON writing and reading derived from a struct's field list (setik/fields.hpp), for the
// files setik writes and reads back (summary.json, sweep.json). Numbers that are not finite
// are written as null and read back as +inf (every such number is a minimum that stayed +inf);
// a null text reads as "". Reading is strict: a missing key, a wrong type or an
// integer out of range is a setik::Error naming the source, the key path and the reason.
#include <Eigen/Core>
#include <cstdint>
#include <limits>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <type_traits>
#include <vector>

#include "setik/error.hpp"
#include "setik/fields.hpp"
#include "setik/numeric.hpp"
#include "setik/yaml/json_number.hpp"

namespace setik {

// Typed, strict access to a parsed JSON document; errors name the source and the key path.
class JsonReader {
 public:
  using json = nlohmann::json;
  explicit JsonReader(std::string source) : source_(std::move(source)) {}

  [[noreturn]] void fail(const std::string& field, const std::string& reason) const {
    throw Error(source_, field, reason);
  }
  static std::string join(const std::string& path, const std::string& key) {
    return path.empty() ? key : path + "." + key;
  }
  const json& at(const json& obj, const std::string& path, const std::string& key) const {
    if (!obj.is_object()) fail(path, "must be a JSON object");
    const auto it = obj.find(key);
    if (it == obj.end()) fail(join(path, key), "missing");
    return *it;
  }
  // A number; null reads as +inf.
  double number(const json& obj, const std::string& path, const std::string& key) const {
    const json& v = at(obj, path, key);
    if (v.is_null()) return kInf;
    if (!v.is_number()) fail(join(path, key), "must be a number or null");
    return v.get<double>();
  }
  template <typename Int>
  Int integer(const json& obj, const std::string& path, const std::string& key) const {
    const json& v = at(obj, path, key);
    if (v.is_number_unsigned()) {  // nlohmann reads every non-negative integer as unsigned
      if (v.get<std::uint64_t>() <= static_cast<std::uint64_t>(std::numeric_limits<Int>::max()))
        return static_cast<Int>(v.get<std::uint64_t>());
    } else if (v.is_number_integer()) {
      if constexpr (std::is_signed_v<Int>)
        if (v.get<std::int64_t>() >= std::numeric_limits<Int>::min()) return static_cast<Int>(v.get<std::int64_t>());
    } else {
      fail(join(path, key), "must be an integer");
    }
    fail(join(path, key), "out of range");
  }
  bool boolean(const json& obj, const std::string& path, const std::string& key) const {
    const json& v = at(obj, path, key);
    if (!v.is_boolean()) fail(join(path, key), "must be true or false");
    return v.get<bool>();
  }
  // A text; with null_ok, null reads as "".
  std::string string(const json& obj, const std::string& path, const std::string& key, bool null_ok = false) const {
    const json& v = at(obj, path, key);
    if (null_ok && v.is_null()) return "";
    if (!v.is_string()) fail(join(path, key), null_ok ? "must be a string or null" : "must be a string");
    return v.get<std::string>();
  }
  Eigen::Vector3d vec3(const json& obj, const std::string& path, const std::string& key) const {
    const json& v = at(obj, path, key);
    const bool ok = v.is_array() && v.size() == 3 && v[0].is_number() && v[1].is_number() && v[2].is_number();
    if (!ok) fail(join(path, key), "must be an array of 3 numbers");
    return {v[0].get<double>(), v[1].get<double>(), v[2].get<double>()};
  }

  // One value of a field list, by its type (a nested struct with a field list: an object).
  template <class M>
  void field(const json& obj, const std::string& path, const std::string& key, M& out) const;
  // Every field of T from the object `obj` at `path`.
  template <HasFields T>
  void fields(const json& obj, const std::string& path, T& out) const {
    forEachField<T>([&](const auto& f) { field(obj, path, std::string(f.key), out.*(f.member)); });
  }

 private:
  std::string source_;
};

template <class M>
void JsonReader::field(const json& obj, const std::string& path, const std::string& key, M& out) const {
  if constexpr (HasFields<M>) fields(at(obj, path, key), join(path, key), out);
  else if constexpr (IsFieldsList<M>::value) {
    const json& a = at(obj, path, key);
    if (!a.is_array()) fail(join(path, key), "must be an array");
    out.assign(a.size(), {});
    for (std::size_t i = 0; i < a.size(); ++i) fields(a[i], join(path, key) + "[" + std::to_string(i) + "]", out[i]);
  }
  else if constexpr (std::is_same_v<M, bool>) out = boolean(obj, path, key);
  else if constexpr (std::is_same_v<M, double>) out = number(obj, path, key);
  else if constexpr (std::is_same_v<M, std::string>) out = string(obj, path, key, true);
  else if constexpr (std::is_same_v<M, Eigen::Vector3d>) out = vec3(obj, path, key);
  else if constexpr (std::is_same_v<M, std::optional<double>>) {
    if (at(obj, path, key).is_null()) out.reset();
    else out = number(obj, path, key);
  } else if constexpr (std::is_integral_v<M>) out = integer<M>(obj, path, key);
  else static_assert(!sizeof(M), "a field of this type has no JSON reading");
}

template <HasFields T>
nlohmann::json fieldsJson(const T& s, bool per_run = true);

// One value of a field list as JSON.
template <class M>
nlohmann::json fieldJson(const M& v) {
  if constexpr (HasFields<M>) return fieldsJson(v);
  else if constexpr (IsFieldsList<M>::value) {
    nlohmann::json a = nlohmann::json::array();
    for (const auto& e : v) a.push_back(fieldsJson(e));
    return a;
  }
  else if constexpr (std::is_same_v<M, bool>) return nlohmann::json(v);
  else if constexpr (std::is_same_v<M, double>) return jsonNumber(v);
  else if constexpr (std::is_same_v<M, std::string>) return nlohmann::json(v);
  else if constexpr (std::is_same_v<M, Eigen::Vector3d>) return nlohmann::json::array({v.x(), v.y(), v.z()});
  else if constexpr (std::is_same_v<M, std::optional<double>>) return v ? jsonNumber(*v) : nlohmann::json(nullptr);
  else if constexpr (std::is_integral_v<M>) return nlohmann::json(v);
  else static_assert(!sizeof(M), "a field of this type has no JSON writing");
}

// The fields of `s` as a JSON object (with per_run false, without those
// marked per_run).
template <HasFields T>
nlohmann::json fieldsJson(const T& s, bool per_run) {
  nlohmann::json j = nlohmann::json::object();
  forEachField<T>([&](const auto& f) {
    if (per_run || !f.per_run) j[std::string(f.key)] = fieldJson(s.*(f.member));
  });
  return j;
}

}  // namespace setik
