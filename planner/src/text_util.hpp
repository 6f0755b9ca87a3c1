// Helpers private to the planner's parsers and messages.
#pragma once

#include <initializer_list>
#include <Eigen/Core>
#include <nlohmann/json.hpp>
#include <string>

#include "tetherplan/model/error.hpp"
#include "tetherplan/model/json_document.hpp"

namespace tetherplan::planner::internal {

// A number for a message: 4 significant digits ("52.31", "45", "0.0001").
std::string FormatNumber(double v);

// A point for a message, 4 significant digits: "(1.5, 1, -1.5)".
std::string Coordinates(const Eigen::Vector3d& p);

using model::OnlyKeys;
using model::ParseJsonDocument;

}  // namespace tetherplan::planner::internal
