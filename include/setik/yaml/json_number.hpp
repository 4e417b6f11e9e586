#pragma once
// A number as JSON: JSON has no infinity or NaN, so a non-finite number is written as null (in
// setik's outputs every such number is a minimum that stayed +inf, or a figure never measured).
#include <cmath>
#include <nlohmann/json.hpp>

namespace setik {

inline nlohmann::json jsonNumber(double x) { return std::isfinite(x) ? nlohmann::json(x) : nlohmann::json(nullptr); }

}  // namespace setik
