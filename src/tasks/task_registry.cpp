#include "setik/tasks/task_registry.hpp"

#include "setik/tasks/task_yaml.hpp"
#include "task_util.hpp"

namespace setik {

namespace {
template <class... Config>
std::vector<std::string_view> namesOf(std::variant<Config...>*) {
  std::vector<std::string_view> names;
  auto add = [&](auto type, const auto& aliases) {
    names.push_back(type);
    names.insert(names.end(), aliases.begin(), aliases.end());
  };
  (add(Config::kType, Config::kYamlAliases), ...);
  return names;
}

template <class Config>
bool matches(std::string_view type) {
  if (type == Config::kType) return true;
  for (std::string_view a : Config::kYamlAliases)
    if (type == a) return true;
  return false;
}

// Reads one entry with the first registered type that claims `type`; false if none does.
template <class... Config>
bool readAny(std::variant<Config...>*, detail::YamlReader& r, const TaskSetup& setup, std::string_view type,
             std::vector<TaskConfig>& out) {
  auto tryOne = [&](auto* tag) {
    using C = std::remove_pointer_t<decltype(tag)>;
    if (!matches<C>(type)) return false;
    std::vector<C> read;
    detail::readTaskEntry(r, setup, type, read);
    out.insert(out.end(), read.begin(), read.end());
    return true;
  };
  return (tryOne(static_cast<Config*>(nullptr)) || ...);
}
}  // namespace

std::string_view taskTypeName(const TaskConfig& task) {
  return std::visit([](const auto& c) { return std::decay_t<decltype(c)>::kType; }, task);
}

const std::vector<std::string_view>& taskTypeNames() {
  static const std::vector<std::string_view> names = namesOf(static_cast<TaskConfig*>(nullptr));
  return names;
}

int taskRows(const TaskConfig& task, const TaskSetup& setup) {
  return std::visit([&](const auto& c) { return c.rows(setup); }, task);
}

std::string taskName(const TaskConfig& task, const TaskSetup& setup) {
  return std::visit([&](const auto& c) { return c.taskName(setup); }, task);
}

void validateTask(const TaskConfig& task, const TaskSetup& setup, const std::string& source,
                  const std::string& field) {
  std::visit(
      [&](const auto& c) {
        detail::validateFields(c, setup, source, field);
        if constexpr (requires { c.validate(setup, source, field); }) c.validate(setup, source, field);
      },
      task);
}

std::unique_ptr<Task> makeTask(const TaskConfig& task, const TaskSetup& setup) {
  return std::visit([&](const auto& c) { return c.build(setup); }, task);
}

namespace detail {
void readTaskYaml(YamlReader& r, const TaskSetup& setup, std::vector<TaskConfig>& out) {
  const std::string type = r.string("type");
  if (!readAny(static_cast<TaskConfig*>(nullptr), r, setup, type, out)) {
    std::string names;
    for (std::string_view n : taskTypeNames()) names += (names.empty() ? "" : ", ") + std::string(n);
    r.fail("type", "unknown task type '" + type + "' (" + names + ")");
  }
  r.finish();
}
}  // namespace detail

}  // namespace setik
