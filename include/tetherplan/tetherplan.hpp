// The umbrella header of tetherplan: model -> control -> planner.
#pragma once

#include "tetherplan/model/error.hpp"
#include "tetherplan/model/kinematics.hpp"
#include "tetherplan/model/plant.hpp"
#include "tetherplan/model/kinematic_plant.hpp"
#include "tetherplan/model/dynamic_plant.hpp"
#include "tetherplan/model/plant_band.hpp"
#include "tetherplan/model/plant_params.hpp"
#include "tetherplan/model/polyline.hpp"
#include "tetherplan/model/random.hpp"

#include "tetherplan/control/executor.hpp"
#include "tetherplan/control/flight.hpp"
#include "tetherplan/control/metrics.hpp"
#include "tetherplan/control/parallel.hpp"
#include "tetherplan/control/position_controller.hpp"
#include "tetherplan/control/rate_limits.hpp"
#include "tetherplan/control/velocity_controller.hpp"
#include "tetherplan/control/waypoint.hpp"

#include "tetherplan/planner/path_io.hpp"
#include "tetherplan/planner/flight_batch.hpp"
#include "tetherplan/planner/flight_judgement.hpp"
#include "tetherplan/planner/optimizer.hpp"
#include "tetherplan/planner/plan.hpp"
#include "tetherplan/planner/planner.hpp"
#include "tetherplan/planner/prediction_model.hpp"
#include "tetherplan/planner/scene.hpp"
#include "tetherplan/planner/spacing.hpp"
#include "tetherplan/planner/tuning.hpp"

#include "tetherplan/mission/export.hpp"
#include "tetherplan/mission/reel_site.hpp"

#include "tetherplan/viewer/flight_files.hpp"
#include "tetherplan/viewer/view_page.hpp"

#include "tetherplan/version.hpp"
