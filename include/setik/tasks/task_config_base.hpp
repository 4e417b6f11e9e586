#pragma once
// TaskConfigBase — the part of a task config (task_setup.hpp) that most task types share: no
// other YAML spellings of the type, a fixed number of rows, the task named by the config's
// `name`, built from the config and the robot. A config derives from
// TaskConfigBase<itself, its task class, its rows> and declares only what differs (a derived
// name, rows that depend on the robot, a task that needs more than the robot); its fields stay
// its own members, written with its fields() from its schema (schema/tasks/).
//
// The docs of the fields that many task types have, for their field lists. A task type's
// header includes this one for all that its config and task need (Eigen, the field lists, Task).
#include <Eigen/Core>
#include <Eigen/Geometry>
#include <array>
#include <memory>
#include <string>
#include <string_view>
#include <tuple>
#include <vector>

#include "setik/fields.hpp"
#include "setik/tasks/task.hpp"
#include "setik/tasks/task_setup.hpp"

namespace setik {

template <class Config, class TaskType, int kRows>
struct TaskConfigBase {
  static constexpr std::array<std::string_view, 0> kYamlAliases{};

  int rows(const TaskSetup&) const { return kRows; }
  std::string taskName(const TaskSetup&) const { return self().name; }
  std::unique_ptr<Task> build(const TaskSetup& setup) const {
    return std::make_unique<TaskType>(self(), setup.robot());
  }

 private:
  const Config& self() const { return static_cast<const Config&>(*this); }
};

namespace task_doc {
inline constexpr const char* kPoint = "the task's point in the link frame [m] (zero: the link frame's origin)";
inline constexpr const char* kOrientationGoal =
    "default orientation goal of the link frame in the base frame: a quaternion, (w, x, y, z) in "
    "Python; YAML `rotation: [x, y, z, w]` or `rpy: [roll, pitch, yaw]` [rad, fixed axes x, y, z]";
}  // namespace task_doc

// The entries of the fields most task types have, for their field lists.
template <class C>
constexpr auto nameField(std::string C::*member) {
  return Field{"name", member, "the task's name (goals and diagnostics refer to it), not empty"};
}
template <class C>
constexpr auto linkField(std::string C::*member) {
  return Field{"link", member, "chain link the task is on; empty = the tip link"};
}
template <class C>
constexpr auto gainField(double C::*member) {
  return Field{"gain_per_s", member, "K [1/s], > 0: the task's reference is σ̇_d + K σ̃"};
}

}  // namespace setik
