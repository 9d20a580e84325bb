// CLI commands of the cell layer: `binpick cell check CELL [--json]`, `binpick cell poses CELL [--json]`.
#include <cstdio>
#include <nlohmann/json.hpp>
#include <ostream>

#include "binpick/cell/cell_check.h"
#include "binpick/grasping/robot_bodies.h"
#include "cli/cli.h"

namespace binpick::cli {
namespace {

struct CellCheckArgs {
  RobotFlags robot;
  std::string cell;
  bool json = false;
  double cone_deg = 45.0;
};

int run_cell_check(const CellCheckArgs& a, Context& ctx) {
  std::vector<std::string> warnings;
  const Cell cell = load_cell(a.cell, &warnings, a.robot.options());
  CellCheckOptions options;
  options.cone_deg = a.cone_deg;
  CellCheckReport report = check_cell(cell, options);
  const RobotBodies robot(cell);
  for (CellCheckItem& item : check_cell_collisions(cell, robot)) report.items.push_back(std::move(item));
  if (a.json) {
    nlohmann::json j;
    j["cell"] = report.cell;
    j["file"] = a.cell;
    j["dof"] = report.dof;
    j["ik"] = report.ik;
    j["ok"] = report.ok();
    j["warnings"] = warnings;
    j["tcps"] = cell.tool.tcp_names();
    for (const auto& i : report.items) j["checks"].push_back({{"name", i.name}, {"ok", i.ok}, {"detail", i.detail}});
    ctx.out << j.dump(2) << "\n";
  } else {
    ctx.out << "cell " << report.cell << " (" << a.cell << ")\n";
    for (const auto& w : warnings) ctx.out << "  warning: " << w << "\n";
    int failed = 0;
    for (const auto& i : report.items) {
      ctx.out << "  [" << (i.ok ? " ok " : "FAIL") << "] " << i.name << ": " << i.detail << "\n";
      failed += i.ok ? 0 : 1;
    }
    ctx.out << (failed == 0 ? "result: all checks passed\n" : "result: " + std::to_string(failed) + " check(s) failed\n");
  }
  return report.ok() ? kOk : kNegative;
}

struct CellPosesArgs {
  RobotFlags robot;
  std::string cell;
  bool json = false;
};

// The flange pose of home, of every scan pose and of the place position: what --flange
// of a lone cloud, and a scan.yaml's base_from_flange, hold for a scan taken there.
int run_cell_poses(const CellPosesArgs& a, Context& ctx) {
  CellLoadOptions o = a.robot.options();
  o.allow_missing_meshes = true;  // kinematics only
  const Cell cell = load_cell(a.cell, nullptr, o);
  struct Named {
    std::string name, kind;  // kind: "home", "scan pose", "place"
    JointVector q;
  };
  std::vector<Named> poses{{"home", "home", cell.home}};
  for (const ScanPose& sp : cell.scan_poses) poses.push_back({sp.name, "scan pose", sp.joints});
  if (cell.place) poses.push_back({cell.place->name, "place", cell.place->joints});
  nlohmann::json j;
  j["cell"] = cell.name;
  j["frame"] = "base_from_flange";
  for (const auto& [name, kind, q] : poses) {
    const Pose p = cell.base_from_flange(q);
    const auto w = quat_wxyz(p);
    char buf[300];
    std::snprintf(buf, sizeof buf, "%.9g %.9g %.9g %.9g %.9g %.9g %.9g", p.translation().x(), p.translation().y(),
                  p.translation().z(), w[0], w[1], w[2], w[3]);
    std::vector<double> joints(q.data(), q.data() + q.size());
    j["poses"].push_back({{"name", name},
                          {"scan_pose", kind == "scan pose"},
                          {"place", kind == "place"},
                          {"joints", joints},
                          {"xyz", {p.translation().x(), p.translation().y(), p.translation().z()}},
                          {"quat_wxyz", {w[0], w[1], w[2], w[3]}},
                          {"flange", buf}});
    if (!a.json) ctx.out << (kind == "home" ? kind : kind + " " + name) << ": --flange \"" << buf << "\"\n";
  }
  if (a.json) ctx.out << j.dump(2) << "\n";
  return kOk;
}

}  // namespace

void add_cell_commands(CLI::App& app, Context& ctx, Runner& runner) {
  CLI::App* cell = app.add_subcommand("cell", "Cell files: validate a cell, print its poses");
  cell->require_subcommand(1);
  auto args = std::make_shared<CellCheckArgs>();
  CLI::App* check = cell->add_subcommand("check", "Load and validate a cell file and print a summary");
  check->add_option("cell", args->cell, "Cell file (e.g. robots/platform1.cell.yaml)")->required();
  add_robot_flags(check, &args->robot);
  check->add_option("--cone-deg", args->cone_deg, "From-above cone around straight down, degrees")
      ->check(CLI::Range(0.0, 90.0));
  check->add_flag("--json", args->json, "Print JSON");
  check->callback([&runner, &ctx, args] { runner = [&ctx, args] { return run_cell_check(*args, ctx); }; });

  auto pargs = std::make_shared<CellPosesArgs>();
  CLI::App* poses = cell->add_subcommand(
      "poses", "Print the flange pose (base_from_flange) of home and of every scan pose, for --flange and scan.yaml");
  poses->add_option("cell", pargs->cell, "Cell file")->required();
  add_robot_flags(poses, &pargs->robot);
  poses->add_flag("--json", pargs->json, "Print JSON");
  poses->callback([&runner, &ctx, pargs] { runner = [&ctx, pargs] { return run_cell_poses(*pargs, ctx); }; });
}

}  // namespace binpick::cli
