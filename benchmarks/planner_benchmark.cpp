// Planner benchmark: ompl::tools::Benchmark over the test scenes and the selectable planners,
// saved as OMPL benchmark logs (ompl_benchmark_statistics turns them into SQLite), and the median
// wall time of tetherplan's whole detour (plan, simplify, dense re-check) for the paper's path 2.
//
//   tetherplan_planner_benchmark [--runs N] [--time-limit S] [--out DIR] [--scenes DIR]
#include <ompl/geometric/planners/informedtrees/BITstar.h>
#include <ompl/geometric/planners/prm/PRMstar.h>
#include <ompl/geometric/planners/rrt/RRTConnect.h>
#include <ompl/geometric/planners/rrt/RRTstar.h>
#include <ompl/tools/benchmark/Benchmark.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <string>
#include <vector>

#include "ompl_tether_space.hpp"
#include "tetherplan/planner/detour.hpp"
#include "tetherplan/planner/path_io.hpp"

namespace tp = tetherplan;
namespace ob = ompl::base;
namespace og = ompl::geometric;

// OMPL 1.5's Benchmark samples each planner's progress properties from a second thread while the
// planner runs; BIT*'s read its nearest-neighbour structure unlocked and crashed here (SIGSEGV in
// NearestNeighborsGNAT::list from BITstar::currentVertexProgressProperty).  The planners run
// without progress properties instead: the log keeps every per-run measurement but no progress.
template <class PlannerT>
class WithoutProgress : public PlannerT {
 public:
  explicit WithoutProgress(const ob::SpaceInformationPtr& si) : PlannerT(si) {
    this->plannerProgressProperties_.clear();
  }
};

struct Query {
  std::string name;
  tp::planner::Scene scene;
  tp::model::Vec3 start, goal;
};

int main(int argc, char** argv) {
  int runs = 20;
  double time_limit = 1.0;
  std::string out = "planner-bench";
  std::string scenes = std::string(TETHERPLAN_SOURCE_DIR) + "/data/scenes";
  for (int i = 1; i + 1 < argc; i += 2) {
    const std::string flag = argv[i], value = argv[i + 1];
    if (flag == "--runs")
      runs = std::max(1, std::atoi(value.c_str()));
    else if (flag == "--time-limit")
      time_limit = std::atof(value.c_str());
    else if (flag == "--out")
      out = value;
    else if (flag == "--scenes")
      scenes = value;
  }
  tp::planner::ConfigureOmpl(1);
  std::filesystem::create_directories(out);
  auto load = [&](const std::string& file) {
    const std::string path = scenes + "/" + file;
    return tp::planner::ParseSceneJson(tp::planner::ReadTextFile(path), path);
  };
  const std::vector<Query> queries{
      {"path2_cone", tp::planner::Scene{}, {1.06, 1.5, 1.06}, {-1.06, 1.5, -1.06}},
      {"studio_pillar", load("studio_pillar.json"), {1.9, 1.0, 0.5}, {0.5, 1.0, 1.9}},
      {"tether_wall", load("tether_wall.json"), {-5.0, 2.2, 4.0}, {5.0, 2.2, 4.0}},
  };
  for (const Query& q : queries) {
    auto setup = tp::planner::internal::MakeQuerySetup(q.scene, q.start, q.goal, tp::planner::DetourOptions{});
    const ob::SpaceInformationPtr& si = setup->getSpaceInformation();
    ompl::tools::Benchmark benchmark(*setup, q.name);
    benchmark.addPlanner(std::make_shared<WithoutProgress<og::RRTConnect>>(si));
    benchmark.addPlanner(std::make_shared<WithoutProgress<og::RRTstar>>(si));
    benchmark.addPlanner(std::make_shared<WithoutProgress<og::BITstar>>(si));
    benchmark.addPlanner(std::make_shared<WithoutProgress<og::PRMstar>>(si));
    ompl::tools::Benchmark::Request request;
    request.maxTime = time_limit;
    request.maxMem = 4096.0;
    request.runCount = static_cast<unsigned>(runs);
    request.displayProgress = false;
    request.simplify = true;
    benchmark.benchmark(request);
    const std::string log = out + "/" + q.name + ".log";
    benchmark.saveResultsToFile(log.c_str());
    std::printf("%s: %d runs per planner, log %s\n", q.name.c_str(), runs, log.c_str());
  }

  // The whole detour of path 2 as `tetherplan plan` runs it, RRTConnect.
  std::vector<double> ms, lengths;
  int found = 0;
  for (int r = 0; r < std::max(runs, 50); ++r) {
    const auto result = tp::planner::PlanDetour(tp::planner::Scene{}, queries[0].start, queries[0].goal, {});
    found += result.status == tp::planner::DetourStatus::kFound ? 1 : 0;
    ms.push_back(result.time_s * 1e3);
    if (!result.path.empty()) lengths.push_back(tp::model::ArcLength(result.path));
  }
  std::sort(ms.begin(), ms.end());
  std::sort(lengths.begin(), lengths.end());
  std::printf(
      "path2 detour (rrtconnect, simplify, dense re-check): %d/%zu found, median %.2f ms, max %.2f ms, "
      "median length %.3f m (straight line 3.0 m)\n",
      found, ms.size(), ms[ms.size() / 2], ms.back(), lengths.empty() ? 0.0 : lengths[lengths.size() / 2]);
  return 0;
}
