// CLI commands of the scene and grasping layers:
//   binpick filter --cell CELL (--scan SCAN | --cloud FILE (--flange POSE | --scan-pose NAME)
//                  [--estimates FILE] | --map FILE.bt) [--object OBJ] [--pose "x y z qw qx qy qz"]
//                  [--objects DIR] [--cone-deg D] [--save-map FILE.bt] [--json]
#include <cstdio>
#include <map>
#include <nlohmann/json.hpp>
#include <ostream>

#include "binpick/core/error.h"
#include "binpick/grasping/grasp_filter.h"
#include "binpick/grasping/pick_scene.h"
#include "binpick/planning/grasp_planner.h"
#include "cli/cli.h"

namespace binpick::cli {
namespace {

struct FilterArgs {
  RobotFlags robot;
  ScanFlags input;
  std::string cell, object, pose, objects, save_map;
  double cone_deg = 45.0;
  bool json = false;
};

nlohmann::json pose_json(const Pose& p) {
  const auto q = quat_wxyz(p);
  return {{"xyz", {p.translation().x(), p.translation().y(), p.translation().z()}}, {"quat_wxyz", {q[0], q[1], q[2], q[3]}}};
}

int run_filter(const FilterArgs& a, Context& ctx) {
  std::vector<std::string> warnings;
  const Cell cell = load_cell(a.cell, &warnings, a.robot.options());
  const ScanInput input = load_scan_input(a.input, cell);
  const Scan& scan = input.scan;
  for (const auto& w : scan.warnings) warnings.push_back(w);
  const std::shared_ptr<const BinMap> map = map_of(a.input.map, a.input.map_frame, cell);
  const PickScene scene = map ? make_pick_scene(cell, scan, *map) : make_pick_scene(cell, scan);
  const std::string cloud_file = a.input.map.empty() ? input.cloud_path : a.input.map;
  // As for plan: a cloud in the wrong units is the input's fault; one with nothing in
  // the bin is reported, and nothing is called feasible in it.
  if (scene.check.verdict == ScanCheck::Verdict::kOutOfRange) throw InputError(cloud_file, "", scene.check.problem);
  for (const auto& w : scene.check.warnings) warnings.push_back(cloud_file + ": " + w);
  if (!scene.check.plannable()) warnings.push_back(cloud_file + ": " + scene.check.problem);
  if (!a.save_map.empty()) scene.map.save(a.save_map);

  // What to filter: the --pose for --object, or the scan's estimates (of --object).
  std::vector<ObjectPose> estimates;
  if (!a.pose.empty()) {
    if (a.object.empty()) throw InputError("--pose", "", "needs --object to say which object the pose is of");
    estimates.push_back({a.object, PoseFrame::kBase, parse_pose(a.pose, "--pose", &warnings), 1.0});
  } else {
    for (const ObjectPose& e : scan.estimates) {
      if (a.object.empty() || e.object == a.object) estimates.push_back(e);
    }
  }
  const auto dirs = object_search_dirs(a.cell, a.objects);
  std::map<std::string, ObjectModel> objects;
  for (const ObjectPose& e : estimates) {
    if (objects.count(e.object) == 0) {
      ObjectModel m = load_object_model(find_object_file(e.object, dirs, input.estimates_path), &warnings);
      check_grasp_tools(m.grasps, cell.tool.tcp_names(), m.grasps_path);
      objects.emplace(e.object, std::move(m));
    }
  }

  const RobotBodies robot(cell);
  GraspFilterOptions options;
  options.cone_deg = a.cone_deg;
  options.reference = cell.scan_poses.front().joints;
  const GraspFilter filter(robot, options);

  nlohmann::json out;
  out["cell"] = cell.name;
  out["scan"] = !a.input.scan.empty() ? a.input.scan : !a.input.cloud.empty() ? a.input.cloud : a.input.map;
  out["map"] = {{"status", scene.map.status() == BinMapStatus::kOk ? "ok" : "no_points_in_bin"},
                {"occupied_voxels", scene.map.occupied_voxel_count()},
                {"resolution_m", scene.map.resolution()},
                {"build_ms", scene.map_ms}};
  out["warnings"] = warnings;
  out["estimates"] = nlohmann::json::array();
  if (!a.json) {
    for (const auto& w : warnings) ctx.out << "warning: " << w << "\n";
    char buf[200];
    std::snprintf(buf, sizeof buf, "map: %zu occupied voxels at %.1f mm, built in %.1f ms%s\n",
                  scene.map.occupied_voxel_count(), scene.map.resolution() * 1000, scene.map_ms,
                  scene.map.status() == BinMapStatus::kOk ? "" : " (no points in the bin)");
    ctx.out << buf;
    if (estimates.empty()) ctx.out << "no pose estimates to filter\n";
  }
  int feasible_total = 0;
  // The world the pick planner filters in: fixtures grown as for planning (once per scan).
  const CollisionWorld grown = scene.world.with_static_clearance(fixture_clearance(MotionOptions{}.resolution_m));
  for (size_t ei = 0; ei < estimates.size(); ++ei) {
    const ObjectPose& e = estimates[ei];
    const ObjectModel& object = objects.at(e.object);
    const Pose base_from_object = e.base_from_object(scene.base_from_sensor);
    const CollisionWorld world = make_pick_world(grown, object, base_from_object, 0.003);
    RobotScratch scratch(robot, world);
    const GraspFilterResult r = filter.filter(object, base_from_object, scratch);
    feasible_total += static_cast<int>(r.feasible.size());
    nlohmann::json je;
    je["object"] = e.object;
    je["score"] = e.score;
    je["base_from_object"] = pose_json(base_from_object);
    je["status"] = to_string(r.status);
    je["message"] = r.message;
    je["grasps"] = object.grasps.grasps.size();
    je["feasible"] = nlohmann::json::array();
    for (const FeasibleGrasp& f : r.feasible) {
      const Grasp& g = object.grasps.grasps[static_cast<size_t>(f.grasp_index)];
      je["feasible"].push_back({{"id", g.id}, {"tool", g.tool}, {"priority", g.priority}, {"variant", f.variant},
                                {"approach_deg", f.approach_angle_deg}, {"ik_pairs", f.pairs.size()}});
    }
    nlohmann::json reasons;
    for (int k = 1; k < kGraspRejectionCount; ++k) reasons[to_string(static_cast<GraspRejection>(k))] = r.reason_counts[static_cast<size_t>(k)];
    je["rejected"] = reasons;
    je["timings_us"] = {{"from_above", r.timings.from_above_us}, {"ik", r.timings.ik_us}, {"tool", r.timings.tool_us},
                        {"arm", r.timings.arm_us}, {"total", r.timings.total_us}};
    out["estimates"].push_back(je);
    if (!a.json) {
      char buf[256];
      std::snprintf(buf, sizeof buf, "\nestimate %zu: %s (score %.2f) at %s\n  %s: %zu of %zu grasps feasible, %.0f us\n", ei + 1,
                    e.object.c_str(), e.score, format_pose(base_from_object).c_str(), to_string(r.status),
                    r.feasible.size(), object.grasps.grasps.size(), r.timings.total_us);
      ctx.out << buf;
      if (!r.message.empty()) ctx.out << "  " << r.message << "\n";
      ctx.out << "  rejected:";
      for (int k = 1; k < kGraspRejectionCount; ++k) {
        if (r.reason_counts[static_cast<size_t>(k)] > 0) {
          ctx.out << " " << to_string(static_cast<GraspRejection>(k)) << " " << r.reason_counts[static_cast<size_t>(k)];
        }
      }
      ctx.out << "\n  grasp   tool      prio  variant  approach\n";
      for (const FeasibleGrasp& f : r.feasible) {
        const Grasp& g = object.grasps.grasps[static_cast<size_t>(f.grasp_index)];
        std::snprintf(buf, sizeof buf, "  %-7s %-9s %4d  %7d  %6.1f deg\n", g.id.c_str(), g.tool.c_str(), g.priority,
                      f.variant, f.approach_angle_deg);
        ctx.out << buf;
      }
    }
  }
  if (a.json) ctx.out << out.dump(2) << "\n";
  return feasible_total > 0 && scene.check.plannable() ? kOk : kNegative;
}

}  // namespace

void add_scene_commands(CLI::App& app, Context& ctx, Runner& runner) {
  auto args = std::make_shared<FilterArgs>();
  CLI::App* f = app.add_subcommand("filter", "Build the bin map of a scan and list the feasible grasps of its pose estimates");
  f->add_option("--cell", args->cell, "Cell file")->required();
  add_robot_flags(f, &args->robot);
  add_scan_flags(f, &args->input);
  f->add_option("--object", args->object, "Object name or object.yaml (default: every estimate in the scan)");
  f->add_option("--pose", args->pose, "Pose estimate base_from_object \"x y z qw qx qy qz\" (needs --object)");
  f->add_option("--objects", args->objects, "Folder of object definitions (default: next to the cell's folder)");
  f->add_option("--cone-deg", args->cone_deg, "From-above cone around straight down, degrees")->check(CLI::Range(0.0, 90.0));
  f->add_option("--save-map", args->save_map, "Write the bin map as an OctoMap .bt file");
  f->add_flag("--json", args->json, "Print JSON");
  f->callback([&runner, &ctx, args] { runner = [&ctx, args] { return run_filter(*args, ctx); }; });
}

}  // namespace binpick::cli
