#include <nlohmann/json.hpp>

#include "binpick/planning/pick_planner.h"
#include "core/atomic_file.h"

namespace binpick {

std::string trajectory_json(const Cell& cell, const PickPlan& plan) {
  nlohmann::json j;
  j["cell"] = cell.name;
  j["status"] = to_string(plan.status);
  j["object"] = plan.object;
  j["estimate_index"] = plan.estimate_index;
  j["grasp"] = plan.grasp_id;
  j["variant"] = plan.variant;
  nlohmann::json names = nlohmann::json::array();
  for (const JointInfo& info : cell.robot->joints()) names.push_back(info.name);
  j["joints"] = names;
  j["motion_time_s"] = plan.motion_time_s;
  j["waypoints"] = nlohmann::json::array();
  const Trajectory& t = plan.trajectory;
  for (size_t k = 0; k < t.waypoints.size(); ++k) {
    nlohmann::json q = nlohmann::json::array();
    for (int i = 0; i < t.waypoints[k].size(); ++i) q.push_back(t.waypoints[k][i]);
    j["waypoints"].push_back({{"t", k < t.times.size() ? t.times[k] : 0.0},
                              {"q", q},
                              {"stage", k == 0 ? "start" : to_string(t.segment_stage[k - 1])}});
  }
  return j.dump(2) + "\n";
}

void write_trajectory(const std::string& path, const Cell& cell, const PickPlan& plan) {
  write_file_atomically(path, trajectory_json(cell, plan));
}

}  // namespace binpick
