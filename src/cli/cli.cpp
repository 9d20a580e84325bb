#include "cli/cli.h"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <exception>
#include <filesystem>
#include <iostream>
#include <optional>

#include <nlohmann/json.hpp>

#include "binpick/core/error.h"
#include "binpick/version.h"

namespace binpick::cli {

ProgressLine::ProgressLine(std::ostream& err, bool tty, int steps)
    : err_(&err), tty_(tty), steps_(tty ? steps : std::min(steps, 10)) {}

void ProgressLine::show(int done, int total, double elapsed_s, const std::string& text) {
  const int step = total > 0 ? done * steps_ / total : 0;
  if (!tty_ && step == last_step_ && done != total) return;
  last_step_ = step;
  const double eta = done > 0 ? elapsed_s * (total - done) / done : 0;
  const int width = 30, filled = total > 0 ? std::min(width, done * width / total) : 0;
  std::string bar(static_cast<size_t>(filled), '#');
  bar.resize(width, '.');
  char buf[64];
  std::snprintf(buf, sizeof buf, "  ETA %.0f s", eta);
  *err_ << (tty_ ? "\r" : "") << "[" << bar << "] " << done << "/" << total << " " << text << buf << (tty_ ? "" : "\n")
        << std::flush;
}

void ProgressLine::finish() {
  if (tty_) *err_ << "\n";
}

CellLoadOptions RobotFlags::options() const {
  CellLoadOptions o;
  o.package_path = package_path;
  if (collision == "mesh") o.collision = LinkCollision::kMesh;
  if (collision == "convex") o.collision = LinkCollision::kConvexHull;
  o.allow_missing_meshes = allow_missing_meshes;
  return o;
}

void add_robot_flags(CLI::App* command, RobotFlags* flags) {
  command->add_option("--package-path", flags->package_path,
                      "Folder that package:// mesh URIs are looked up in (repeatable; searched before the cell's "
                      "robot.package_path and ROS_PACKAGE_PATH)");
  command->add_option("--collision", flags->collision,
                      "How link meshes are tested: convex (their convex hulls) or mesh (their triangles); "
                      "default: the cell's robot.collision, else convex")
      ->check(CLI::IsMember({"convex", "mesh"}));
  command->add_flag("--allow-missing-meshes", flags->allow_missing_meshes,
                    "A collision mesh that cannot be found or read is a warning listing its link, not an error");
}

void add_scan_flags(CLI::App* command, ScanFlags* flags) {
  command->add_option("--scan", flags->scan, "Scan directory (with scan.yaml, its cloud and pose estimates)");
  command->add_option("--cloud", flags->cloud, "A lone point cloud (PCD or PLY, sensor frame) instead of --scan");
  command->add_option("--flange", flags->flange,
                      "Flange pose at capture of --cloud, base_from_flange \"x y z qw qx qy qz\" (binpick cell poses "
                      "prints the cell's)");
  command->add_option("--scan-pose", flags->scan_pose, "Or the cell's scan pose the --cloud was taken at, by name");
  command->add_option("--estimates", flags->estimates,
                      "Pose estimates of --cloud or --map: a YAML file with `estimates:` as in scan.yaml");
  command->add_option("--map", flags->map,
                      "An octomap of the scene (.bt) to plan in, instead of the map built from the cloud");
  command->add_option("--map-frame", flags->map_frame, "Frame of the --map's voxels: base (the robot's) or bin")
      ->check(CLI::IsMember({"base", "bin"}));
}

ScanInput load_scan_input(const ScanFlags& f, const Cell& cell) {
  ScanInput in;
  if (!f.scan.empty()) {
    for (const auto& [flag, value] : {std::pair<const char*, const std::string*>{"--cloud", &f.cloud},
                                      {"--flange", &f.flange},
                                      {"--scan-pose", &f.scan_pose},
                                      {"--estimates", &f.estimates}}) {
      if (!value->empty()) throw InputError(flag, "", "is for a scan without a directory: give it or --scan, not both");
    }
    try {
      in.scan = load_scan(f.scan);
    } catch (const InputError& e) {
      if (e.source() != f.scan) throw;
      throw InputError(e.source(), e.where(),
                       e.problem() + " (a lone cloud: --cloud FILE with --flange or --scan-pose, and --estimates)");
    }
    in.cloud_path = (std::filesystem::path(f.scan) / in.scan.cloud_file).string();
    in.estimates_path = (std::filesystem::path(f.scan) / "scan.yaml").string();
    return in;
  }
  if (f.cloud.empty() && f.map.empty()) throw InputError("--scan", "", "give a scan: --scan DIR, --cloud FILE or --map FILE");
  if (!f.flange.empty() && !f.scan_pose.empty()) throw InputError("--flange", "", "give --flange or --scan-pose, not both");
  Pose base_from_flange;
  if (!f.flange.empty()) {
    base_from_flange = parse_pose(f.flange, "--flange");
  } else if (!f.scan_pose.empty()) {
    const auto it = std::find_if(cell.scan_poses.begin(), cell.scan_poses.end(),
                                 [&](const ScanPose& s) { return s.name == f.scan_pose; });
    if (it == cell.scan_poses.end()) {
      std::string names;
      for (const ScanPose& s : cell.scan_poses) names += (names.empty() ? "" : ", ") + s.name;
      throw InputError("--scan-pose", "", "the cell has no scan pose '" + f.scan_pose + "' (it has: " + names + ")");
    }
    base_from_flange = cell.base_from_flange(it->joints);
  } else if (!f.cloud.empty()) {
    throw InputError("--cloud", "", "needs the flange pose it was taken at: --flange \"x y z qw qx qy qz\" or --scan-pose NAME");
  } else {
    base_from_flange = cell.base_from_flange(cell.scan_poses.front().joints);
  }
  in.scan = scan_from_files(f.cloud, base_from_flange, f.estimates);
  in.cloud_path = f.cloud;
  in.estimates_path = f.estimates;
  return in;
}

std::shared_ptr<const BinMap> map_of(const std::string& path, const std::string& frame, const Cell& cell,
                                     const BinMapOptions& options) {
  if (path.empty()) return nullptr;
  const BinMap::Frame f = frame == "bin" ? BinMap::Frame::kBin : BinMap::Frame::kBase;
  return std::make_shared<const BinMap>(BinMap::from_octomap(path, cell.bin, f, options));
}

std::vector<std::string> object_search_dirs(const std::string& cell_path, const std::string& objects_flag) {
  namespace fs = std::filesystem;
  std::vector<std::string> dirs;
  if (!objects_flag.empty()) dirs.push_back(objects_flag);
  if (!cell_path.empty()) dirs.push_back((fs::path(cell_path).parent_path() / ".." / "objects").lexically_normal().string());
  dirs.push_back("objects");
  dirs.push_back(BINPICK_INSTALL_DATADIR "/binpick/objects");
  return dirs;
}

namespace {

// With --json an error is a JSON document on standard output too, for a program that
// reads only that: {"error": {"file", "key", "line", "message"}, "exit_code"}. `where`
// is a key ("bin.inner_size[2]"), a line ("line 12"), a key with its line
// ("static_geometri (line 60)") or empty.
void print_json_error(std::ostream& out, int code, const std::string& file, const std::string& where,
                      const std::string& message) {
  nlohmann::json j;
  j["file"] = file.empty() ? nlohmann::json(nullptr) : nlohmann::json(file);
  std::string key = where;
  nlohmann::json line = nullptr;
  const size_t at = where.rfind("line ");
  if (at != std::string::npos) {
    const size_t digits = at + 5;
    size_t end = digits;
    while (end < where.size() && std::isdigit(static_cast<unsigned char>(where[end]))) ++end;
    if (end > digits) {
      line = std::stoi(where.substr(digits, end - digits));
      key = where.substr(0, at);
      while (!key.empty() && (key.back() == ' ' || key.back() == '(')) key.pop_back();
    }
  }
  j["key"] = key.empty() ? nlohmann::json(nullptr) : nlohmann::json(key);
  j["line"] = line;
  j["message"] = message;
  out << nlohmann::json{{"error", j}, {"exit_code", code}}.dump(2) << "\n";
}

// The number `text` reads as (CLI11's own conversion), or nullopt.
std::optional<double> number_of(const std::string& text) {
  double v = 0;
  if (!CLI::detail::lexical_cast(text, v)) return std::nullopt;
  return v;
}

CLI::Validator number_check(const char* name, const char* wanted, bool (*ok)(double)) {
  return CLI::Validator(
      [wanted, ok](std::string& text) -> std::string {
        const std::optional<double> v = number_of(text);
        if (!v) return "'" + text + "' is not a number";
        if (!std::isfinite(*v) || !ok(*v)) return "must be " + std::string(wanted) + ", got " + text;
        return "";
      },
      name);
}

}  // namespace

const CLI::Validator kPositive = number_check("POSITIVE", "a finite number > 0", [](double v) { return v > 0; });
const CLI::Validator kNonNegative = number_check("NONNEGATIVE", "a finite number >= 0", [](double v) { return v >= 0; });
const char* const kObjectOrderHelp =
    "Which part to try first: expected_success (the learned success of its best feasible grasp, or, for a policy "
    "that learns its own estimates, of the grasp it would try, x score) or score";

void require_finite_numbers(CLI::App& app) {
  static const CLI::Validator finite = number_check("", "a finite number", [](double) { return true; });
  for (CLI::Option* o : app.get_options()) {
    if (o->get_type_name().find("FLOAT") != std::string::npos) o->check(finite);
  }
  for (CLI::App* sub : app.get_subcommands([](CLI::App*) { return true; })) require_finite_numbers(*sub);
}

int run(int argc, const char* const* argv, std::ostream& out, std::ostream& err) {
  CLI::App app{"binpick: pick planner and learner for industrial bin picking"};
  app.require_subcommand(1);
  // Every option's default shows in --help (subcommands inherit this).
  app.option_defaults()->always_capture_default();
  bool json = false;
  for (int i = 1; i < argc; ++i) json = json || std::string(argv[i]) == "--json";
  const auto fail = [&](int code, const std::string& file, const std::string& where, const std::string& message,
                        const std::string& text) {
    err << text << "\n";
    if (json) print_json_error(out, code, file, where, message);
    return code;
  };
  app.set_version_flag("--version", std::string("binpick ") + kVersion);
  Context ctx{out, err, std::vector<std::string>(argv, argv + argc)};
  Runner runner;
  add_robot_commands(app, ctx, runner);
  add_cell_commands(app, ctx, runner);
  add_learning_commands(app, ctx, runner);
  add_calibration_commands(app, ctx, runner);
  add_scene_commands(app, ctx, runner);
  add_plan_commands(app, ctx, runner);
  add_experiment_commands(app, ctx, runner);
  add_bench_commands(app, ctx, runner);
  require_finite_numbers(app);
  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp&) {
    out << app.help();
    return kOk;
  } catch (const CLI::CallForAllHelp&) {
    out << app.help("", CLI::AppFormatMode::All);
    return kOk;
  } catch (const CLI::CallForVersion&) {
    out << "binpick " << kVersion << "\n";
    return kOk;
  } catch (const CLI::ParseError& e) {
    return fail(kBadInput, "", "", e.what(), std::string("binpick: error: ") + e.what() + "\nRun with --help for usage.");
  }
  if (!runner) return kOk;
  try {
    const int code = runner();
    // A report that did not reach its reader (a full disk, a closed pipe) is a failure,
    // not a success.
    out.flush();
    if (!out) {
      err << "binpick: error: standard output: cannot write (disk full or output closed)\n";
      return kBadInput;
    }
    return code;
  } catch (const InputError& e) {
    return fail(kBadInput, e.source(), e.where(), e.problem(), std::string("binpick: error: ") + e.what());
  } catch (const std::filesystem::filesystem_error& e) {
    // Always about a path the user gave (a symlink loop, a directory that cannot be read).
    return fail(kBadInput, e.path1().string(), "", e.code().message(),
                "binpick: error: " + e.path1().string() + ": " + e.code().message());
  } catch (const std::exception& e) {
    return fail(kInternal, "", "", e.what(), std::string("binpick: internal error: ") + e.what());
  }
}

}  // namespace binpick::cli
