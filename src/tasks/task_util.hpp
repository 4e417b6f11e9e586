#pragma once
// Internal helpers shared by the task sources (not installed).
#include <Eigen/Geometry>
#include <cmath>
#include <sstream>
#include <string>
#include <string_view>
#include <type_traits>
#include <vector>

#include "setik/error.hpp"
#include "setik/fields.hpp"
#include "setik/robot_model.hpp"
#include "setik/tasks/task_setup.hpp"
#include "setik/yaml/field_yaml.hpp"
#include "setik/yaml/yaml_reader.hpp"

namespace setik::detail {

inline std::string num(double v) {
  std::ostringstream s;
  s << v;
  return s.str();
}

// Chain link index by name; empty = tip. Throws naming source/field.
inline int resolveLink(const RobotModel& model, const std::string& link, const std::string& source,
                       const std::string& field) {
  if (link.empty()) return model.numLinks() - 1;
  auto i = model.findLink(link);
  if (!i) {
    std::string names;
    for (const auto& l : model.links()) names += (names.empty() ? "" : ", ") + l.name;
    throw Error(source, field, "unknown link '" + link + "' (chain links: " + names + ")");
  }
  return *i;
}

inline void requireFinite(double v, const std::string& source, const std::string& field) {
  if (!std::isfinite(v)) throw Error(source, field, "must be finite, got " + num(v));
}

template <class V>
inline void requireFiniteVec(const V& v, const std::string& source, const std::string& field) {
  if (!v.allFinite()) throw Error(source, field, "must be finite");
}

inline void requireGain(double gain, const std::string& source, const std::string& field) {
  if (!std::isfinite(gain) || gain <= 0.0)
    throw Error(source, field, "must be finite and > 0, got " + num(gain));
}

// A gain [1/s] from YAML: `key` (default `fallback`), > 0; the old spelling `gain...` without
// the unit is refused with the new name.
inline double readGain(YamlReader& r, const std::string& key, double fallback) {
  r.renamed(key.substr(0, key.size() - 6), key);  // "gain_per_s" → "gain"
  const double g = r.number(key, fallback);
  if (!(g > 0)) r.fail(key, "must be > 0 [1/s], got " + num(g));
  return g;
}

inline std::string sub(const std::string& field, const char* member) {
  return field.empty() ? std::string(member) : field + "." + member;
}

// A field that is a gain [1/s] (its key ends in gain_per_s): read with readGain, checked with
// requireGain.
inline bool isGainKey(std::string_view key) { return key.ends_with("gain_per_s"); }

// The checks that a task config's field list implies, in the list's order (the type's
// validate() adds its own): a `name` with a non-empty default must not be empty (an empty
// default means the task derives its name), a `link` must be a chain link, vectors must be
// finite, quaternions finite and non-zero, gains finite and > 0. Errors name
// source and field.<key>.
template <HasFields C>
void validateFields(const C& c, const TaskSetup& setup, const std::string& source, const std::string& field) {
  const C defaults{};
  forEachField<C>([&](const auto& f) {
    const auto& v = c.*(f.member);
    using M = std::remove_cvref_t<decltype(v)>;
    const std::string path = sub(field, f.key.data());  // the keys are string literals
    if constexpr (std::is_same_v<M, std::string>) {
      if (f.key == "name" && v.empty() && !(defaults.*(f.member)).empty()) throw Error(source, path, "must not be empty");
      if (f.key == "link") resolveLink(setup.robot(), v, source, path);
    } else if constexpr (std::is_same_v<M, Eigen::Vector3d> || std::is_same_v<M, Eigen::VectorXd>) {
      requireFiniteVec(v, source, path);
    } else if constexpr (std::is_same_v<M, Eigen::Quaterniond>) {
      if (!v.coeffs().allFinite() || v.norm() < 1e-9) throw Error(source, path, "must be a finite, non-zero quaternion");
    } else if constexpr (std::is_same_v<M, double>) {
      if (isGainKey(f.key)) requireGain(v, source, path);
    }
  });
}

// One YAML task entry of type C (`type`: its kType or an alias). The fields of C's list are
// read under their YAML keys (gains with readGain, a quaternion as an orientation: `rotation`
// or `rpy`; not the ownYaml fields), then the type's
// own keys: C::readOwnYaml for one task, or C::expandYaml, which appends the entry's tasks
// (several joints, the six walls of a box); a type with neither is the one config read.
template <HasFields C>
void readTaskEntry(YamlReader& r, const TaskSetup& setup, std::string_view type, std::vector<C>& out) {
  C c;
  forEachYamlField<C>([&](const auto& f) {
    const std::string key(f.yamlKey());
    auto& v = c.*(f.member);
    using M = std::remove_cvref_t<decltype(v)>;
    if constexpr (std::is_same_v<M, Eigen::Quaterniond>) {
      if (auto R = r.orientation()) v = *R;  // `rotation: [x, y, z, w]` or `rpy: [r, p, y]`
    } else if constexpr (std::is_same_v<M, double>) {
      v = isGainKey(key) ? readGain(r, key, v) : r.number(key, v);
    } else {
      readField(r, key, v);
    }
  });
  if constexpr (requires { c.readOwnYaml(r, setup); }) c.readOwnYaml(r, setup);
  if constexpr (requires { c.expandYaml(r, setup, type, out); }) c.expandYaml(r, setup, type, out);
  else out.push_back(c);
}

}  // namespace setik::detail
