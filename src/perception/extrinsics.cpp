#include "setik/perception/extrinsics.hpp"

#include <yaml-cpp/yaml.h>

#include <cmath>
#include <fstream>
#include <iomanip>
#include <sstream>

#include "setik/error.hpp"

namespace setik {

Eigen::Matrix3d rotationFromRpy(double r, double p, double y) {
  return (Eigen::AngleAxisd(y, Eigen::Vector3d::UnitZ()) * Eigen::AngleAxisd(p, Eigen::Vector3d::UnitY()) *
          Eigen::AngleAxisd(r, Eigen::Vector3d::UnitX()))
      .toRotationMatrix();
}

namespace {
std::vector<double> numbers(const YAML::Node& root, const std::string& source, const char* key, std::size_t n) {
  const YAML::Node node = root[key];
  if (!node.IsSequence() || node.size() != n)
    throw Error(source, key, "must be a list of " + std::to_string(n) + " numbers");
  std::vector<double> out;
  for (std::size_t i = 0; i < n; ++i) {
    double v;
    try {
      v = node[i].as<double>();
    } catch (const YAML::Exception&) {
      throw Error(source, std::string(key) + "[" + std::to_string(i) + "]", "is not a number");
    }
    if (!std::isfinite(v)) throw Error(source, std::string(key) + "[" + std::to_string(i) + "]", "must be finite");
    out.push_back(v);
  }
  return out;
}
}  // namespace

Extrinsics parseExtrinsics(const std::string& text, const std::string& source) {
  YAML::Node root;
  try {
    root = YAML::Load(text);
  } catch (const YAML::Exception& e) {
    throw Error(source, "", std::string("not valid YAML: ") + e.what());
  }
  if (!root.IsMap()) throw Error(source, "", "must be a YAML map with translation and rotation or rpy");
  Extrinsics e;
  auto str = [&](const char* key) {
    if (!root[key]) return std::string();
    try {
      return root[key].as<std::string>();
    } catch (const YAML::Exception&) {
      throw Error(source, key, "must be a string");
    }
  };
  e.parent_frame = str("parent_frame");
  e.child_frame = str("child_frame");
  if (!root["translation"]) throw Error(source, "translation", "missing");
  const auto t = numbers(root, source, "translation", 3);
  const bool has_q = static_cast<bool>(root["rotation"]), has_rpy = static_cast<bool>(root["rpy"]);
  if (has_q && has_rpy) throw Error(source, "rotation", "give either rotation or rpy, not both");
  if (!has_q && !has_rpy) throw Error(source, "rotation", "missing (give rotation: [x, y, z, w] or rpy: [r, p, y])");
  Eigen::Matrix3d R;
  if (has_q) {
    const auto q = numbers(root, source, "rotation", 4);
    Eigen::Quaterniond quat(q[3], q[0], q[1], q[2]);
    const double n = quat.norm();
    if (std::abs(n - 1.0) > 1e-3) {
      std::ostringstream os;
      os << "quaternion [x, y, z, w] must be unit length (within 1e-3), its norm is " << std::setprecision(9) << n;
      throw Error(source, "rotation", os.str());
    }
    R = quat.normalized().toRotationMatrix();
  } else {
    const auto rpy = numbers(root, source, "rpy", 3);
    R = rotationFromRpy(rpy[0], rpy[1], rpy[2]);
  }
  e.X_parent_child.setIdentity();
  e.X_parent_child.linear() = R;
  e.X_parent_child.translation() = Eigen::Vector3d(t[0], t[1], t[2]);
  return e;
}

Extrinsics loadExtrinsics(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw Error(path, "", "cannot open extrinsics file");
  std::stringstream ss;
  ss << in.rdbuf();
  return parseExtrinsics(ss.str(), path);
}

std::string formatExtrinsics(const Extrinsics& e) {
  const Eigen::Quaterniond q(e.X_parent_child.linear());
  const Eigen::Vector3d& t = e.X_parent_child.translation();
  std::ostringstream os;
  os << std::setprecision(15);  // 1e-15 relative: ample for a pose, and readable
  os << "parent_frame: " << (e.parent_frame.empty() ? "base" : e.parent_frame) << "\n";
  os << "child_frame: " << (e.child_frame.empty() ? "camera" : e.child_frame) << "\n";
  os << "translation: [" << t.x() << ", " << t.y() << ", " << t.z() << "]\n";
  os << "rotation: [" << q.x() << ", " << q.y() << ", " << q.z() << ", " << q.w() << "]\n";
  return os.str();
}

void writeExtrinsics(const std::string& path, const Extrinsics& e) {
  std::ofstream out(path);
  if (!out) throw Error(path, "", "cannot write extrinsics file");
  out << formatExtrinsics(e);
  if (!out) throw Error(path, "", "cannot write extrinsics file");
}

}  // namespace setik
