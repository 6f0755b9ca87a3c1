#include "text_util.hpp"

#include <algorithm>
#include <sstream>

#include "tetherplan/model/error.hpp"

namespace tetherplan::planner::internal {

std::string FormatNumber(double v) {
  std::ostringstream os;
  os.precision(4);
  os << v;
  return os.str();
}

std::string Coordinates(const Eigen::Vector3d& p) {
  std::ostringstream os;
  os.precision(4);
  os << "(" << p.x() << ", " << p.y() << ", " << p.z() << ")";
  return os.str();
}

}  // namespace tetherplan::planner::internal
