// CLI commands of the cell layer: `binpick cell check CELL [--json]`.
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

}  // namespace

void add_cell_commands(CLI::App& app, Context& ctx, Runner& runner) {
  CLI::App* cell = app.add_subcommand("cell", "Cell files: validate a cell");
  cell->require_subcommand(1);
  auto args = std::make_shared<CellCheckArgs>();
  CLI::App* check = cell->add_subcommand("check", "Load and validate a cell file and print a summary");
  check->add_option("cell", args->cell, "Cell file (e.g. robots/platform1.cell.yaml)")->required();
  add_robot_flags(check, &args->robot);
  check->add_option("--cone-deg", args->cone_deg, "From-above cone around straight down, degrees")
      ->check(CLI::Range(0.0, 90.0));
  check->add_flag("--json", args->json, "Print JSON");
  check->callback([&runner, &ctx, args] { runner = [&ctx, args] { return run_cell_check(*args, ctx); }; });
}

}  // namespace binpick::cli
