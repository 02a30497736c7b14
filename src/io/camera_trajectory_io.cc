#include "vantage/io/camera_trajectory_io.h"

#include <array>
#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <map>
#include <sstream>
#include <vector>

#include "read_file.h"
#include "vantage/core/error.h"
#include "vantage/core/numbers.h"

namespace vantage {
namespace {

constexpr std::array<const char*, 8> kColumns = {"time_s", "x", "y", "z", "qw", "qx", "qy", "qz"};

std::vector<std::string> SplitCells(const std::string& line) {
  std::vector<std::string> cells;
  std::stringstream in(line);
  std::string cell;
  while (std::getline(in, cell, ',')) {
    const auto first = cell.find_first_not_of(" \t\r");
    const auto last = cell.find_last_not_of(" \t\r");
    cells.push_back(first == std::string::npos ? "" : cell.substr(first, last - first + 1));
  }
  if (!line.empty() && line.back() == ',') cells.push_back("");
  return cells;
}

double Number(const std::string& text, const std::string& where) {
  double value = 0.0;
  char* end = nullptr;
  errno = 0;
  if (IsDecimalNumber(text)) value = std::strtod(text.c_str(), &end);
  VANTAGE_THROW_UNLESS(IsDecimalNumber(text) && end == text.c_str() + text.size() && errno == 0 &&
                           std::isfinite(value),
                       where << ": \"" << text << "\" is not a number");
  return value;
}

}  // namespace

CameraTrajectory ParseCameraTrajectory(const std::string& csv_text, const std::string& source) {
  std::stringstream in(csv_text);
  std::string line;
  int number = 0;
  std::map<std::string, std::size_t> column_of;
  CameraTrajectory trajectory;
  while (std::getline(in, line)) {
    ++number;
    if (!line.empty() && line.back() == '\r') line.pop_back();
    if (line.find_first_not_of(" \t") == std::string::npos || line[0] == '#') continue;
    const std::vector<std::string> cells = SplitCells(line);
    const std::string at = source + ":" + std::to_string(number);
    if (column_of.empty()) {
      for (std::size_t i = 0; i < cells.size(); ++i) column_of.emplace(cells[i], i);
      for (const char* name : kColumns) {
        VANTAGE_THROW_UNLESS(column_of.count(name) != 0, at << ": " << name
                                                            << ": missing from the header (want "
                                                            << "time_s,x,y,z,qw,qx,qy,qz)");
      }
      continue;
    }
    std::array<double, 8> v{};
    for (std::size_t k = 0; k < kColumns.size(); ++k) {
      const std::size_t i = column_of.at(kColumns[k]);
      VANTAGE_THROW_UNLESS(i < cells.size(), at << ": " << kColumns[k] << ": missing (the line has "
                                                << cells.size() << " cells)");
      v[k] = Number(cells[i], at + ": " + kColumns[k]);
    }
    Eigen::Quaterniond q(v[4], v[5], v[6], v[7]);
    VANTAGE_THROW_UNLESS(std::abs(q.norm() - 1.0) < 1e-3,
                         at << ": qw,qx,qy,qz: the quaternion's norm is " << q.norm() << ", not 1");
    q.normalize();
    TimedCameraPose pose;
    pose.time_s = v[0];
    pose.X_WC.linear() = q.toRotationMatrix();
    pose.X_WC.translation() = Eigen::Vector3d(v[1], v[2], v[3]);
    VANTAGE_THROW_UNLESS(trajectory.poses.empty() || pose.time_s > trajectory.poses.back().time_s,
                         at << ": time_s: " << FormatNumber(pose.time_s)
                            << " is not after the line before ("
                            << FormatNumber(trajectory.poses.back().time_s) << ")");
    trajectory.poses.push_back(pose);
  }
  VANTAGE_THROW_UNLESS(!trajectory.poses.empty(), source << ": no camera pose");
  Validate(trajectory, source);
  return trajectory;
}

CameraTrajectory LoadCameraTrajectory(const std::string& path) {
  return ParseCameraTrajectory(detail::ReadInputFile(path, "camera poses"), path);
}

}  // namespace vantage
