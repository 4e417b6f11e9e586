#pragma once
// setik::Error — the one exception type of setik. Its message names the source (a file or
// an API argument), the field and the reason, e.g.
//   "scenarios/x.yaml: tasks[2].gain: must be positive, got -1".
#include <stdexcept>
#include <string>

namespace setik {

class Error : public std::runtime_error {
 public:
  explicit Error(const std::string& message) : std::runtime_error(message) {}
  Error(const std::string& source, const std::string& field, const std::string& reason)
      : std::runtime_error(compose(source, field, reason)) {}

 private:
  static std::string compose(const std::string& source, const std::string& field,
                             const std::string& reason) {
    std::string m = source;
    if (!field.empty()) m += (m.empty() ? "" : ": ") + field;
    return m + (m.empty() ? "" : ": ") + reason;
  }
};

}  // namespace setik
