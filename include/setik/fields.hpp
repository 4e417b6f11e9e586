#pragma once
// Field lists: a plain configuration or summary struct has a static function that returns its
// fields as a tuple,
//
//   struct SafetyConfig {
//     double perception_timeout_s = 0.100;
//     ...
//     static constexpr auto fields() {
//       using C = SafetyConfig;
//       return std::tuple{Field{"perception_timeout_s", &C::perception_timeout_s,
//                               "max age of the newest obstacle data [s]"}, ...};
//     }
//   };
//
// and everything that reads, writes or shows the struct derives from that list: the YAML
// reading (setik/yaml/field_yaml.hpp: the same strict errors that name file, key and reason),
// JSON writing and reading (setik/yaml/field_json.hpp), the Python attributes, and the
// reference tables of docs/ (`setik reference`). The members and the list are not written by
// hand: each field is one entry of a schema file (schema/<area>/<header>.yaml: its type,
// default and meaning), from which scripts/generate_fields.py writes the struct's
// "setik/<area>/fields/<Struct>.inc", included in the struct's body. A new field is then one
// schema entry and nowhere else. Range checks stay in the struct's validate().
#include <Eigen/Core>
#include <cmath>
#include <cstdio>
#include <string>
#include <string_view>
#include <tuple>
#include <type_traits>
#include <utility>
#include <vector>

namespace setik {

template <class T, class M>
struct Field {
  std::string_view key;   // its name in YAML, JSON and Python (a string literal)
  M T::*member;
  std::string_view doc;   // one line: meaning, units, what 0 or inf mean
  bool per_run = false;   // (summaries) meaningful for one run only, not for a sweep's totals
  std::string_view yaml_key = {};  // its YAML key where that differs from `key` (set by inYaml)

  // The key of the YAML files (and of the reference tables): yaml_key, else key.
  constexpr std::string_view yamlKey() const { return yaml_key.empty() ? key : yaml_key; }
  // The same field under another YAML key (`offset` for p_link): the Python attribute keeps `key`.
  constexpr Field inYaml(std::string_view yaml) const {
    Field f = *this;
    f.yaml_key = yaml;
    return f;
  }
};
template <class T, class M>
Field(const char*, M T::*, const char*) -> Field<T, M>;
template <class T, class M>
Field(const char*, M T::*, const char*, bool) -> Field<T, M>;

// A field that the struct's own YAML reading reads (a key with rules of its own: a choice of
// spellings, a size given by the robot, several tasks from one entry): the reading derived from
// the list (readFields) leaves it alone, as it leaves a field that YAML does not have at all
// (yaml_key kNotInYaml); the Python attributes, JSON and the tables take both as any other field.
template <class T, class M>
struct OwnYamlField : Field<T, M> {};
template <class T, class M>
constexpr OwnYamlField<T, M> ownYaml(const Field<T, M>& f) {
  return {f};
}
inline constexpr std::string_view kNotInYaml = "-";

template <class F>
inline constexpr bool kIsOwnYaml = false;
template <class T, class M>
inline constexpr bool kIsOwnYaml<OwnYamlField<T, M>> = true;

template <class T>
concept HasFields = requires { T::fields(); };

// A list of structs that have field lists (std::vector<T>): written as a list of mappings.
template <class M>
struct IsFieldsList : std::false_type {};
template <HasFields E, class A>
struct IsFieldsList<std::vector<E, A>> : std::true_type {};

// f(field) for each field of T, in the list's order.
template <HasFields T, class F>
constexpr void forEachField(F&& f) {
  std::apply([&f](const auto&... field) { (f(field), ...); }, T::fields());
}

// f(field) for each field of T that the reading derived from the list reads (not the ownYaml
// ones, nor those not in YAML).
template <HasFields T, class F>
constexpr void forEachYamlField(F&& f) {
  forEachField<T>([&f](const auto& field) {
    if constexpr (!kIsOwnYaml<std::remove_cvref_t<decltype(field)>>)
      if (field.yamlKey() != kNotInYaml) f(field);
  });
}

// The key path of the first field in which a and b differ ("" when none does; a nested
// struct's fields as "outer.inner", a list's as "list[i].inner"; numbers compared with ==, so
// NaN differs from itself).
template <HasFields T>
std::string firstDifference(const T& a, const T& b) {
  std::string diff;
  forEachField<T>([&](const auto& f) {
    if (!diff.empty()) return;
    using M = std::remove_cvref_t<decltype(a.*(f.member))>;
    if constexpr (HasFields<M>) {
      const std::string inner = firstDifference(a.*(f.member), b.*(f.member));
      if (!inner.empty()) diff = std::string(f.key) + "." + inner;
    } else if constexpr (IsFieldsList<M>::value) {
      const M &x = a.*(f.member), &y = b.*(f.member);
      if (x.size() != y.size()) diff = std::string(f.key);
      for (std::size_t i = 0; i < x.size() && diff.empty(); ++i) {
        const std::string inner = firstDifference(x[i], y[i]);
        if (!inner.empty()) diff = std::string(f.key) + "[" + std::to_string(i) + "]." + inner;
      }
    } else if (!(a.*(f.member) == b.*(f.member))) {
      diff = std::string(f.key);
    }
  });
  return diff;
}

// A field's value as a short text, for the reference tables and the Python docs: numbers as
// %g ("inf" for infinity), booleans as true/false, texts quoted, 3-vectors as [x, y, z]; ""
// for anything else (a nested struct, a dynamic vector).
template <class M>
std::string fieldText(const M& v) {
  auto number = [](double x) {
    if (std::isinf(x)) return std::string(x > 0 ? "inf" : "-inf");
    char buf[32];
    std::snprintf(buf, sizeof buf, "%g", x);
    return std::string(buf);
  };
  if constexpr (std::is_same_v<M, bool>) return v ? "true" : "false";
  else if constexpr (std::is_arithmetic_v<M>) return number(static_cast<double>(v));
  else if constexpr (std::is_same_v<M, std::string>) return "\"" + v + "\"";
  else if constexpr (std::is_same_v<M, Eigen::Vector3d>)
    return "[" + number(v.x()) + ", " + number(v.y()) + ", " + number(v.z()) + "]";
  else return "";
}

}  // namespace setik
