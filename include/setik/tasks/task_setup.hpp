#pragma once
// TaskSetup — what a task type sees while it is configured: the robot and the controller's
// control points. Every task type is described once, in its own header and source, by its
// config struct, which provides next to the implementation:
//
//   struct XTaskConfig : TaskConfigBase<XTaskConfig, XTask, rows> {   // task_config_base.hpp
//     static constexpr std::string_view kType = "x";          // YAML `type:`, summaries, errors
//     ...fields with their defaults...                         // the YAML defaults are the same
//     static constexpr auto fields();                          // setik/fields.hpp: each field's
//                                                              // key, YAML key, doc
//     // Optional, each where the type needs it:
//     static constexpr std::array<std::string_view, N> kYamlAliases{...};  // other YAML spellings
//     int rows(const TaskSetup&) const;                        // rows of σ and J (base: `rows`)
//     std::string taskName(const TaskSetup&) const;            // base: `name`
//     std::unique_ptr<Task> build(const TaskSetup&) const;     // base: XTask(config, robot)
//     // The checks beyond those the field list implies (a name that has a default is not empty,
//     // a link exists, vectors are finite, gains > 0: detail::validateFields).
//     void validate(const TaskSetup&, const std::string& source, const std::string& field) const;
//     // YAML: the list's fields are read under their YAML keys; then the keys the list leaves
//     // to the type (ownYaml), for one task, or an entry that gives several tasks.
//     void readOwnYaml(detail::YamlReader&, const TaskSetup&);
//     void expandYaml(detail::YamlReader&, const TaskSetup&, std::string_view type,
//                     std::vector<XTaskConfig>& out) const;
//   };
//
// and one line in task_registry.hpp. The variant of all configs, the factory, the YAML loader,
// the Python classes, the reference tables (docs/reference.md) and the list of type names in
// error messages all derive from that line.
#include <memory>
#include <span>

#include "setik/control_point.hpp"
#include "setik/robot_model.hpp"

namespace setik {

namespace detail {
class YamlReader;  // strict YAML mapping reader (library-internal)
}

class Task;

struct TaskSetup {
  RobotModelPtr model;                          // never null
  std::span<const ControlPoint> control_points;  // the controller's, index = ObstacleInput index
  const RobotModel& robot() const { return *model; }
};

}  // namespace setik
