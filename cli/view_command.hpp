// The view pages that `view`, `simulate --view` and `bench --view` write (docs/viewer.md).
#pragma once

#include <string>
#include <vector>

#include "tetherplan/planner/flight_batch.hpp"
#include "tetherplan/planner/flight_judgement.hpp"
#include "tetherplan/viewer/view_page.hpp"

namespace tetherplan::cli {

// Fills what the trials lack, writes the page atomically and says so on stderr.
void WriteViewPage(const std::string& path, viewer::ViewInput input, const std::vector<std::string>& inputs);

}  // namespace tetherplan::cli
