#include "parse.hpp"

#include <cmath>
#include <sstream>
#include <vector>

#include "setik/error.hpp"

namespace setik::cli {

Eigen::VectorXd parseVector(const std::string& text, const std::string& what) {
  std::vector<double> values;
  std::stringstream ss(text);
  std::string item;
  while (std::getline(ss, item, ',')) {
    std::size_t used = 0;
    double v = 0.0;
    try {
      v = std::stod(item, &used);
    } catch (const std::exception&) {
      throw Error("", what, "'" + item + "' is not a number");
    }
    if (item.find_first_not_of(" \t", used) != std::string::npos)
      throw Error("", what, "'" + item + "' is not a number");
    if (!std::isfinite(v)) throw Error("", what, "'" + item + "' is not a finite number");
    values.push_back(v);
  }
  if (values.empty()) throw Error("", what, "no values given");
  return Eigen::Map<const Eigen::VectorXd>(values.data(), static_cast<Eigen::Index>(values.size()));
}

}  // namespace setik::cli
