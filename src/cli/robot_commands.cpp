// CLI commands of the kinematics layer:
//   binpick robot check URDF [--base LINK] [--tip LINK] [--samples N] [--seed S] [--package-path DIR]
//                            [--collision convex|mesh] [--srdf FILE] [--json]
#include <memory>
#include <ostream>

#include "binpick/kinematics/robot_check.h"
#include "cli/cli.h"

namespace binpick::cli {
namespace {

struct RobotCheckArgs {
  std::string urdf;
  RobotCheckOptions options;
  std::string collision = "convex";
  bool json = false;
};

int run_robot_check(const RobotCheckArgs& a, Context& ctx) {
  RobotCheckOptions options = a.options;
  options.collision = a.collision == "mesh" ? LinkCollision::kMesh : LinkCollision::kConvexHull;
  for (const std::string& d : ros_package_path()) options.package_path.push_back(d);
  const RobotCheckReport report = check_robot(a.urdf, options);
  ctx.out << (a.json ? robot_check_json(report) + "\n" : robot_check_text(report));
  return report.passed ? kOk : kNegative;
}

}  // namespace

void add_robot_commands(CLI::App& app, Context& ctx, Runner& runner) {
  CLI::App* robot = app.add_subcommand("robot", "Robot models: inspect a URDF and its inverse kinematics");
  robot->require_subcommand(1);
  auto args = std::make_shared<RobotCheckArgs>();
  CLI::App* check = robot->add_subcommand(
      "check", "Load a URDF, report its joints and which IK applies, and run random FK -> IK round trips");
  check->add_option("urdf", args->urdf, "URDF file (missing meshes are reported, not an error)")->required();
  check->add_option("--base", args->options.base_link, "Base link of the chain (default: the URDF's root)");
  check->add_option("--tip", args->options.tip_link, "Tip link of the chain (default: the single leaf)");
  check->add_option("--samples", args->options.samples, "Number of random round trips")
      ->check(CLI::Range(1, 10000000))
      ->capture_default_str();
  check->add_option("--seed", args->options.seed, "Seed of the random configurations")->capture_default_str();
  check->add_option("--package-path", args->options.package_path,
                    "Folder that package:// mesh URIs are looked up in (repeatable; then ROS_PACKAGE_PATH)");
  check->add_option("--collision", args->collision, "How link meshes are tested: convex or mesh")
      ->check(CLI::IsMember({"convex", "mesh"}))
      ->capture_default_str();
  check->add_option("--srdf", args->options.srdf, "MoveIt SRDF of the robot: its disabled collision pairs");
  check->add_flag("--json", args->json, "Print JSON");
  check->callback([&runner, &ctx, args] { runner = [&ctx, args] { return run_robot_check(*args, ctx); }; });
}

}  // namespace binpick::cli
