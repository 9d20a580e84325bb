// CLI command of the planning layer:
//   binpick plan --cell CELL (--scan SCAN | --cloud FILE (--flange POSE | --scan-pose NAME)
//                [--estimates FILE] | --map FILE.bt [--estimates FILE]) [--object OBJ] [--objects DIR]
//                [--planner NAME] [--seed S] [--budget-ms B] [--object-order O] [--json] [--out trajectory.json]
// Plans one pick of the scan: every estimate of a known object in the object order until
// one is solved; exit 0 when solved, 1 when not.
#include <cstdio>
#include <map>
#include <nlohmann/json.hpp>
#include <ostream>

#include "binpick/core/error.h"
#include "binpick/planning/pick_planner.h"
#include "cli/cli.h"

namespace binpick::cli {
namespace {

struct PlanArgs {
  RobotFlags robot;
  ScanFlags input;
  std::string cell, object, objects, planner = MotionOptions{}.planner, out, object_order = "expected_success";
  std::uint64_t seed = 1;
  double budget_ms = 1000;
  bool json = false;
};

int run_plan(const PlanArgs& a, Context& ctx) {
  std::vector<std::string> warnings;
  Cell cell = load_cell(a.cell, &warnings, a.robot.options());
  const ScanInput input = load_scan_input(a.input, cell);
  const Scan& scan = input.scan;
  for (const auto& w : scan.warnings) warnings.push_back(w);
  if (a.budget_ms < 0) throw InputError("--budget-ms", "", "must be >= 0");

  std::vector<ObjectPose> estimates;
  for (const ObjectPose& e : scan.estimates) {
    if (a.object.empty() || e.object == a.object) estimates.push_back(e);
  }
  const auto dirs = object_search_dirs(a.cell, a.objects);
  std::vector<ObjectModel> objects;
  std::map<std::string, bool> loaded;
  for (const ObjectPose& e : estimates) {
    if (loaded[e.object]) continue;
    loaded[e.object] = true;
    objects.push_back(load_object_model(find_object_file(e.object, dirs, input.estimates_path), &warnings));
  }

  PlanOptions options;
  options.motion.planner = a.planner;
  options.motion.seed = a.seed;
  options.budget_ms = a.budget_ms;
  options.grasp_budget_ms = std::min(options.grasp_budget_ms, a.budget_ms);
  options.motion.validate();
  PickPlannerOptions popts;
  popts.object_order = object_order_from_string(a.object_order);
  const PickPlanner planner(std::move(cell), std::move(objects), popts);
  options.map = map_of(a.input.map, a.input.map_frame, planner.cell(), popts.map);
  const PickPlan p = planner.plan(scan, estimates, options);
  // Messages about the scene name the file it came from.
  const std::string cloud_file = a.input.map.empty() ? input.cloud_path : a.input.map;
  // A cloud in the wrong units is the input's fault (exit 2); a cloud with nothing in the
  // bin is a scan that cannot be picked from (exit 1), both named.
  if (p.status == PlanStatus::kScanOutOfRange) throw InputError(cloud_file, "", p.message);
  for (const auto& w : p.warnings) warnings.push_back(cloud_file + ": " + w);

  nlohmann::json out;
  out["status"] = to_string(p.status);
  out["message"] = p.message;
  out["warnings"] = warnings;
  out["object"] = p.object;
  out["estimate_index"] = p.estimate_index;
  out["grasp"] = p.grasp_id;
  out["variant"] = p.variant;
  out["feasible_grasps"] = p.feasible_grasps;
  out["tried"] = nlohmann::json::array();
  for (const GraspTry& t : p.tried) {
    out["tried"].push_back({{"grasp", t.grasp_id}, {"priority", t.priority}, {"status", to_string(t.status)},
                            {"message", t.message}, {"direct", t.direct}, {"plan_ms", t.plan_ms}});
  }
  out["timings_ms"] = {{"map", p.timings.map_ms}, {"filter", p.timings.filter_ms}, {"plan", p.timings.plan_ms},
                       {"validate", p.timings.validate_ms}, {"total", p.timings.total_ms}};
  // The waypoints as `--out` writes them (trajectory_json), with the path's figures.
  const nlohmann::json written = nlohmann::json::parse(trajectory_json(planner.cell(), p));
  out["trajectory"] = {{"waypoint_count", p.trajectory.waypoints.size()}, {"motion_time_s", p.motion_time_s},
                       {"path_length_rad", p.path_length_rad}, {"direct_transfer", p.direct},
                       {"transfer_from_above", p.transfer_from_above}, {"transfer_roadmap", p.transfer_roadmap},
                       {"place", planner.cell().place ? nlohmann::json(planner.cell().place->name) : nlohmann::json()},
                       {"direct_place", p.place_direct}, {"place_via_kept_way", p.place_via},
                       {"place_up_out_of_the_bin", p.place_up}, {"place_roadmap", p.place_roadmap},
                       {"segments_replanned", p.segments_replanned},
                       {"return_kept", p.return_kept},
                       {"joints", written["joints"]}, {"waypoints", written["waypoints"]}};
  out["candidates"] = nlohmann::json::array();
  for (const PickCandidate& c : p.candidates) {
    out["candidates"].push_back({{"estimate_index", c.estimate_index}, {"object", c.object}, {"score", c.score},
                                 {"pose_class", c.pose_class}, {"filtered", c.filtered},
                                 {"feasible_grasps", c.feasible_grasps}, {"best_success", c.best_success},
                                 {"value", c.value}, {"rank", c.rank}, {"status", to_string(c.status)},
                                 {"grasps_tried", c.grasps_tried}});
  }
  if (!a.out.empty() && p.status == PlanStatus::kSolved) write_trajectory(a.out, planner.cell(), p);
  if (a.json) {
    ctx.out << out.dump(2) << "\n";
  } else {
    for (const auto& w : warnings) ctx.out << "warning: " << w << "\n";
    char buf[300];
    ctx.out << to_string(p.status) << ": " << (p.status == PlanStatus::kNoPointsInBin ? cloud_file + ": " : "")
            << p.message << "\n";
    if (p.estimate_index >= 0) {
      std::snprintf(buf, sizeof buf, "object: %s (estimate %d), %d feasible grasps\n", p.object.c_str(), p.estimate_index + 1,
                    p.feasible_grasps);
      ctx.out << buf;
    }
    if (!p.tried.empty()) ctx.out << "grasps tried:\n";
    for (const GraspTry& t : p.tried) {
      std::snprintf(buf, sizeof buf, "  %-8s prio %-3d %-18s %7.1f ms  %s\n", t.grasp_id.c_str(), t.priority, to_string(t.status),
                    t.plan_ms, t.message.c_str());
      ctx.out << buf;
    }
    std::snprintf(buf, sizeof buf, "timings: map %.1f ms, filter %.1f ms, plan %.1f ms, validate %.1f ms, total %.1f ms\n",
                  p.timings.map_ms, p.timings.filter_ms, p.timings.plan_ms, p.timings.validate_ms, p.timings.total_ms);
    ctx.out << buf;
    if (p.status == PlanStatus::kSolved) {
      std::snprintf(buf, sizeof buf,
                    "chosen grasp: %s (variant %d)\ntrajectory: %zu waypoints, %s, path %.2f rad, estimated motion %.2f s\n",
                    p.grasp_id.c_str(), p.variant, p.trajectory.waypoints.size(),
                    p.direct ? "direct transfer" : p.transfer_from_above ? "transfer in from above"
                                                 : p.transfer_roadmap      ? "transfer through the cell's roadmap"
                                                                           : "planned transfer",
                    p.path_length_rad, p.motion_time_s);
      ctx.out << buf;
      if (planner.cell().place) {
        ctx.out << "place '" << planner.cell().place->name << "': "
                << (p.place_direct ? "direct" : p.place_via ? "along the kept way" : p.place_up ? "straight up out of the bin, then on"
                    : p.place_roadmap ? "through the cell's roadmap" : "planned")
                << " with the part, back to the start " << (p.return_kept ? "on the kept path" : "planned") << "\n";
      }
      if (!a.out.empty()) ctx.out << "trajectory written to " << a.out << "\n";
    }
  }
  return p.status == PlanStatus::kSolved ? kOk : kNegative;
}

}  // namespace

void add_plan_commands(CLI::App& app, Context& ctx, Runner& runner) {
  auto args = std::make_shared<PlanArgs>();
  CLI::App* c = app.add_subcommand("plan", "Plan one pick of a scan: object, grasp, trajectory and timings");
  c->add_option("--cell", args->cell, "Cell file")->required();
  add_robot_flags(c, &args->robot);
  add_scan_flags(c, &args->input);
  c->add_option("--object", args->object, "Only estimates of this object (default: all)");
  c->add_option("--objects", args->objects, "Folder of object definitions (default: next to the cell's folder)");
  c->add_option("--planner", args->planner, "OMPL planner: " + [] {
    std::string s;
    for (const auto& n : planner_names()) s += (s.empty() ? "" : ", ") + n;
    return s;
  }());
  c->add_option("--seed", args->seed, "Seed of the planner's random sampling");
  c->add_option("--object-order", args->object_order, kObjectOrderHelp);
  c->add_option("--budget-ms", args->budget_ms, "Planning budget of the pick, milliseconds");
  c->add_option("--out", args->out, "Write the trajectory (times, joint values, stages) as JSON");
  c->add_flag("--json", args->json, "Print JSON");
  c->callback([&runner, &ctx, args] { runner = [&ctx, args] { return run_plan(*args, ctx); }; });
}

}  // namespace binpick::cli
