#pragma once
// Shared helpers of the Python bindings (module setik._setik): argument checks that turn wrong
// shapes, dtypes and non-finite values into setik.Error, NumPy views of C++ buffers, and the
// field binder used by every plain config struct (keyword constructor, repr, field list).
#include <pybind11/eigen.h>
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <Eigen/Core>
#include <algorithm>
#include <Eigen/Geometry>
#include <string>
#include <vector>

#include "setik/error.hpp"
#include "setik/fields.hpp"
#include "setik/robot_model.hpp"

namespace setik::python {

namespace py = pybind11;

void bindModel(py::module_& m);
void bindConfig(py::module_& m);
void bindController(py::module_& m);
void bindPerception(py::module_& m);
void bindSim(py::module_& m);

// A numeric array of exactly `rows` values from a NumPy array or a sequence of numbers, as
// float64. Throws setik::Error(source, field, reason) for another size, a non-numeric dtype
// or (with finite) NaN/Inf.
Eigen::VectorXd vectorArg(py::handle value, const std::string& source, const std::string& field, Eigen::Index rows,
                          bool finite = true);
Eigen::Vector3d vec3Arg(py::handle value, const std::string& source, const std::string& field, bool finite = true);
// A 4×4 homogeneous transform (last row 0 0 0 1, rotation orthonormal within 1e-6).
Eigen::Isometry3d poseArg(py::handle value, const std::string& source, const std::string& field);
// Copy `value` into `target` without reallocating it (NumPy views of it stay valid).
void assignInPlace(Eigen::Ref<Eigen::VectorXd> target, py::handle value, const std::string& source,
                   const std::string& field);
// 4×4 NumPy array of a pose.
py::array_t<double> poseArray(const Eigen::Isometry3d& X);
// A chain link given by name (str) or index (int).
int linkArg(const RobotModel& model, py::handle link);

// Read-only NumPy view of `count` doubles at `data` (stride `stride` elements); `owner` is kept
// alive by the view.
py::array readOnlyView(const double* data, py::ssize_t count, py::ssize_t stride, py::handle owner);
void makeReadOnly(py::array& a);

// One string per item of `items`: name(item).
template <class Items, class Name>
std::vector<std::string> namesOf(const Items& items, Name name) {
  std::vector<std::string> names;
  for (const auto& item : items) names.emplace_back(name(item));
  return names;
}

// json.loads(text).
py::object parseJson(const std::string& text);

// Binds the members of a plain struct as properties and gives the class a keyword constructor
// (every field by name, unknown names are setik.Error), __repr__ and a `fields` list.
// Vector members are NumPy arrays: fixed-size ones (Vector3d) are writable views of the struct,
// dynamic ones (VectorXd) copies; assignment checks the size (3, or any for VectorXd).
template <class T>
class Fields {
 public:
  explicit Fields(py::class_<T>& cls) : cls_(cls) {}

  template <class M>
  Fields& field(const char* name, M T::*member, const char* doc) {
    cls_.def_readwrite(name, member, doc);
    names_.emplace_back(name);
    return *this;
  }
  Fields& vec3(const char* name, Eigen::Vector3d T::*member, const char* doc) {
    const std::string source = className();
    cls_.def_property(
        name, [member](T& self) -> Eigen::Vector3d& { return self.*member; },
        [member, source, field = std::string(name)](T& self, py::handle v) {
          self.*member = vec3Arg(v, source, field, false);
        },
        doc);  // getter: a view (reference_internal)
    names_.emplace_back(name);
    return *this;
  }
  Fields& vecX(const char* name, Eigen::VectorXd T::*member, const char* doc) {
    const std::string source = className();
    cls_.def_property(
        name, [member](const T& self) { return Eigen::VectorXd(self.*member); },
        [member, source, field = std::string(name)](T& self, py::handle v) {
          self.*member = vectorArg(v, source, field, -1, false);
        },
        doc);
    names_.emplace_back(name);
    return *this;
  }
  // Quaternion member as (w, x, y, z).
  Fields& quat(const char* name, Eigen::Quaterniond T::*member, const char* doc) {
    const std::string source = className();
    cls_.def_property(
        name,
        [member](const T& self) {
          const Eigen::Quaterniond& q = self.*member;
          return Eigen::Vector4d(q.w(), q.x(), q.y(), q.z());
        },
        [member, source, field = std::string(name)](T& self, py::handle v) {
          const Eigen::VectorXd q = vectorArg(v, source, field + " (w, x, y, z)", 4, false);
          self.*member = Eigen::Quaterniond(q[0], q[1], q[2], q[3]);
        },
        doc);
    names_.emplace_back(name);
    return *this;
  }
  // Every field of T's field list (setik/fields.hpp), each by its type, its doc naming the
  // default and a YAML key that differs; `finish()` follows.
  Fields& all() requires HasFields<T> {
    const T defaults{};
    forEachField<T>([this, &defaults](const auto& f) {
      using M = std::remove_reference_t<decltype(std::declval<T&>().*(f.member))>;
      // The doc with the default value (pybind11 copies both texts); a field list's keys are
      // string literals, so their views are NUL-terminated.
      const std::string value = fieldText(defaults.*(f.member));
      const bool yaml_differs = f.yamlKey() != f.key && f.yamlKey() != kNotInYaml;
      const std::string doc = std::string(f.doc) + (value.empty() ? "" : " (default " + value + ")") +
                              (yaml_differs ? " (YAML `" + std::string(f.yamlKey()) + "`)" : "");
      if constexpr (std::is_same_v<M, Eigen::Vector3d>) vec3(f.key.data(), f.member, doc.c_str());
      else if constexpr (std::is_same_v<M, Eigen::VectorXd>) vecX(f.key.data(), f.member, doc.c_str());
      else if constexpr (std::is_same_v<M, Eigen::Quaterniond>) quat(f.key.data(), f.member, doc.c_str());
      else field(f.key.data(), f.member, doc.c_str());
    });
    return *this;
  }
  // Any other property (its own getter and setter).
  template <class Get, class Set>
  Fields& property(const char* name, Get get, Set set, const char* doc) {
    cls_.def_property(name, get, set, doc);
    names_.emplace_back(name);
    return *this;
  }
  // Adds the keyword constructor, __repr__ and `fields`; call last.
  void finish() {
    const std::vector<std::string> names = names_;
    const std::string source = className();
    cls_.def(py::init([names, source](const py::kwargs& kwargs) {
               py::object obj = py::cast(T{});
               for (const auto& [key, value] : kwargs) {
                 const std::string k = py::str(key);
                 if (std::find(names.begin(), names.end(), k) == names.end())
                   throw Error(source, k, "unknown field (fields: " + joined(names) + ")");
                 obj.attr(key) = value;
               }
               return obj.cast<T>();
             }),
             ("Default values, changed by keyword: " + joined(names_) + ".").c_str());
    cls_.def("__repr__", [names, source](py::object self) {
      std::string r = source + "(";
      for (std::size_t i = 0; i < names.size(); ++i)
        r += (i ? ", " : "") + names[i] + "=" + std::string(py::repr(self.attr(names[i].c_str())));
      return r + ")";
    });
    cls_.def_property_readonly_static(
        "fields", [names](py::object) { return names; }, "Names of the fields (the keyword arguments).");
  }

 private:
  std::string className() const { return py::str(cls_.attr("__name__")); }
  static std::string joined(const std::vector<std::string>& names) {
    std::string s;
    for (const std::string& n : names) s += (s.empty() ? "" : ", ") + n;
    return s;
  }
  py::class_<T>& cls_;
  std::vector<std::string> names_;
};

}  // namespace setik::python
