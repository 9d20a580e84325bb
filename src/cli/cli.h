// The binpick command line: a table of subcommand groups whose runners live in the
// library, so every command is testable in-process (binpick::cli::run).
//
// Exit codes (README, "Exit codes"):
//   0  done, result good
//   1  done, but the result is negative (a check failed, data degenerate, no plan)
//   2  bad input or usage: the message names the file, the key or line, the problem
//   3  internal error (a bug: please report it with the command line)
#pragma once

#include <CLI/CLI.hpp>
#include <functional>
#include <iosfwd>
#include <memory>
#include <string>
#include <vector>

#include "binpick/cell/cell.h"
#include "binpick/scene/bin_map.h"
#include "binpick/scene/scan.h"

namespace binpick::cli {

enum ExitCode : int { kOk = 0, kNegative = 1, kBadInput = 2, kInternal = 3 };

struct Context {
  std::ostream& out;
  std::ostream& err;
  std::vector<std::string> argv;  // the command line (argv[0] first)
};

// A subcommand's parse callback stores what to run here; run() calls it after parsing.
using Runner = std::function<int()>;

// The progress line of a long command on stderr: "[#####.....] done/total <text>  ETA
// n s", rewritten in place on a terminal (at most `steps` times); otherwise (a log file,
// CI) one line per 1/`steps` of the total, and never more than one per 10%.
class ProgressLine {
 public:
  ProgressLine(std::ostream& err, bool tty, int steps);
  void show(int done, int total, double elapsed_s, const std::string& text);
  // Ends the line on a terminal.
  void finish();

 private:
  std::ostream* err_;
  bool tty_;
  int steps_;
  int last_step_ = -1;
};

// Checks of number options that say what is wrong in the option's own terms, and refuse
// nan and inf (CLI11 reads both as numbers, and its range checks let nan through).
extern const CLI::Validator kPositive;     // a finite number > 0
extern const CLI::Validator kNonNegative;  // a finite number >= 0
// The help of --object-order, one text for every command that has it.
extern const char* const kObjectOrderHelp;
// Adds the finite-number check to every floating-point option of `app` and of its
// subcommands, checked or not (run() calls it once all commands are added).
void require_finite_numbers(CLI::App& app);

// One function per command group; each adds its subcommands to `app`.
void add_robot_commands(CLI::App& app, Context& ctx, Runner& runner);
void add_cell_commands(CLI::App& app, Context& ctx, Runner& runner);
void add_learning_commands(CLI::App& app, Context& ctx, Runner& runner);
void add_calibration_commands(CLI::App& app, Context& ctx, Runner& runner);
void add_scene_commands(CLI::App& app, Context& ctx, Runner& runner);
void add_plan_commands(CLI::App& app, Context& ctx, Runner& runner);
void add_experiment_commands(CLI::App& app, Context& ctx, Runner& runner);
void add_bench_commands(CLI::App& app, Context& ctx, Runner& runner);

// The flags of every command that loads a cell, for its robot's collision meshes:
//   --package-path DIR (repeatable; before the cell's robot.package_path and ROS_PACKAGE_PATH)
//   --collision convex|mesh (overrides robot.collision)
//   --allow-missing-meshes (an unresolved mesh is a warning, not an error)
struct RobotFlags {
  std::vector<std::string> package_path;
  std::string collision;  // "" = as the cell file says
  bool allow_missing_meshes = false;
  CellLoadOptions options() const;
};
void add_robot_flags(CLI::App* command, RobotFlags* flags);

// Where a command's scan comes from (filter, plan): a scan directory (--scan DIR), or
// loose files: --cloud FILE (PCD or PLY, sensor frame) taken with the flange at --flange
// "x y z qw qx qy qz" (or at the cell's --scan-pose NAME), with --estimates FILE.yaml
// (`estimates:` as in scan.yaml). --map FILE.bt replaces the map built from the cloud by
// an octomap of the scene (--map-frame base|bin), and then no cloud is needed; without a
// flange pose the cell's first scan pose is taken.
struct ScanFlags {
  std::string scan, cloud, flange, scan_pose, estimates, map, map_frame = "base";
};
void add_scan_flags(CLI::App* command, ScanFlags* flags);
struct ScanInput {
  Scan scan;
  std::string cloud_path;      // for messages about the cloud ("" without one)
  std::string estimates_path;  // the file the estimates came from ("" without)
};
// Throws InputError naming the flag for a combination that does not make sense.
ScanInput load_scan_input(const ScanFlags& flags, const Cell& cell);
// A --map file read in its --map-frame ("base" or "bin") and resampled into the cell's
// bin; null when `path` is empty.
std::shared_ptr<const BinMap> map_of(const std::string& path, const std::string& frame, const Cell& cell,
                                     const BinMapOptions& options = {});

// Where objects are looked up by name, in order: the --objects flag, the objects/ folder
// next to the cell file's folder (robots/../objects), ./objects, the installed data.
std::vector<std::string> object_search_dirs(const std::string& cell_path, const std::string& objects_flag);

// Parses argv and runs the chosen command; never throws.
int run(int argc, const char* const* argv, std::ostream& out, std::ostream& err);

}  // namespace binpick::cli
