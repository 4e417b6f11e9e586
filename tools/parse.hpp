#pragma once
// Parsing of small command-line values.
#include <Eigen/Core>
#include <string>

namespace setik::cli {

// "v1,v2,..." to a vector; every value must be a finite number. Throws setik::Error naming
// `what` (e.g. "--q").
Eigen::VectorXd parseVector(const std::string& text, const std::string& what);

}  // namespace setik::cli
