#pragma once
// YAML reading derived from a struct's field list (setik/fields.hpp): each field present in the
// mapping (under its YAML key; not the ownYaml ones) is read by its type, with YamlReader's errors (file, key path, reason); an absent key
// keeps the struct's default. A nested struct that has a field list is a child mapping, read
// whole (an unknown key in it is an error). Range checks are the struct's validate().
#include <Eigen/Core>
#include <string>
#include <type_traits>

#include "setik/fields.hpp"
#include "setik/yaml/yaml_reader.hpp"

namespace setik::detail {

template <HasFields T>
void readFields(YamlReader& r, T& out);

// One value of a field list, by its type.
template <class M>
void readField(YamlReader& r, const std::string& key, M& v) {
  if constexpr (HasFields<M>) {
    if (r.has(key)) {
      YamlReader c = r.child(key);
      readFields(c, v);
      c.finish();
    }
  } else if constexpr (std::is_same_v<M, bool>) {
    v = r.boolean(key, v);
  } else if constexpr (std::is_same_v<M, int>) {
    v = r.integer(key, v);
  } else if constexpr (std::is_same_v<M, double>) {
    v = r.number(key, v);
  } else if constexpr (std::is_same_v<M, std::string>) {
    v = r.string(key, v);
  } else if constexpr (std::is_same_v<M, Eigen::Vector3d>) {
    v = r.vec3(key, v);
  } else {
    static_assert(!sizeof(M), "a field of this type has no YAML reading");
  }
}

// The fields of T present in `r`, each by its YAML key (the caller finishes `r`: other keys
// may follow); fields marked ownYaml are left to the caller.
template <HasFields T>
void readFields(YamlReader& r, T& out) {
  forEachYamlField<T>([&](const auto& f) { readField(r, std::string(f.yamlKey()), out.*(f.member)); });
}

// A mapping that holds T's fields and nothing else, read over `out` (the defaults) and finished.
template <HasFields T>
T readStruct(YamlReader r, T out = {}) {
  readFields(r, out);
  r.finish();
  return out;
}

}  // namespace setik::detail
