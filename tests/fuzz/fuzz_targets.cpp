#include "fuzz_targets.h"

#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>

#include "bench/depth_png.h"
#include "binpick/bench/bop_dataset.h"
#include "binpick/bench/scan_set.h"
#include "binpick/calibration/calibration_file.h"
#include "binpick/calibration/pose_log.h"
#include "binpick/cell/cell.h"
#include "binpick/core/error.h"
#include "binpick/kinematics/kinematic_chain.h"
#include "binpick/kinematics/srdf.h"
#include "binpick/learning/attempt_csv.h"
#include "binpick/learning/experience_log.h"
#include "binpick/objects/grasp_database.h"
#include "binpick/objects/object_model.h"
#include "binpick/scene/bin_map.h"
#include "binpick/scene/point_cloud.h"
#include "binpick/scene/scan.h"

#ifndef BINPICK_SOURCE_DIR
#error "BINPICK_SOURCE_DIR must name the source tree (the shipped robots and objects)"
#endif

namespace binpick::fuzz {
namespace {

namespace fs = std::filesystem;

// A private copy of the shipped robots, objects and one scan, in which each entry point
// replaces one file: a cell file then finds its URDF and calibration, an object file
// its mesh and grasps, a scan its cloud.
class Workspace {
 public:
  static Workspace& get() {
    static Workspace w;
    return w;
  }
  fs::path path(const std::string& rel) const { return root_ / rel; }
  const Cell& cell() const { return cell_; }

  std::string put(const std::string& rel, const std::string& bytes) const {
    const fs::path p = root_ / rel;
    fs::create_directories(p.parent_path());
    std::ofstream(p, std::ios::binary | std::ios::trunc).write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
    return p.string();
  }

  ~Workspace() {
    std::error_code ec;
    fs::remove_all(root_, ec);
  }

 private:
  Workspace() {
    std::string tmpl = (fs::temp_directory_path() / "binpick-fuzz-XXXXXX").string();
    if (::mkdtemp(tmpl.data()) == nullptr) std::abort();
    root_ = tmpl;
    const fs::path src(BINPICK_SOURCE_DIR);
    fs::copy(src / "robots", root_ / "robots", fs::copy_options::recursive);
    fs::copy(src / "objects", root_ / "objects", fs::copy_options::recursive);
    fs::create_directories(root_ / "scan");
    fs::create_directories(root_ / "bop");
    fs::copy(src / "benchmarks/data/platform1/binpick/0000/cloud.pcd", root_ / "scan/cloud.pcd");
    fs::copy(src / "benchmarks/data/platform1/binpick/0000/scan.yaml", root_ / "scan/scan.yaml");
    fs::copy(src / "benchmarks/data/platform1/test/000001", root_ / "bop/000001", fs::copy_options::recursive);
    fs::copy(src / "benchmarks/data/platform1/models", root_ / "bop/models", fs::copy_options::recursive);
    fs::copy(src / "benchmarks/data/platform1/binpick_mapping.yaml", root_ / "bop/binpick_mapping.yaml");
    cell_ = load_cell((root_ / "robots/platform1.cell.yaml").string());
  }

  fs::path root_;
  Cell cell_;
};

// Bad bytes must end in an InputError; that is the one accepted answer. True when the
// bytes were read.
template <typename F>
bool expect_clean(F&& read) {
  try {
    read();
    return true;
  } catch (const InputError&) {
    return false;
  }
}

bool pcd(const std::string& b) {
  return expect_clean([&] { read_point_cloud(Workspace::get().put("in/cloud.pcd", b)); });
}
bool ply_cloud(const std::string& b) {
  return expect_clean([&] { read_point_cloud(Workspace::get().put("in/cloud.ply", b)); });
}
bool ply_mesh(const std::string& b) {
  return expect_clean([&] { load_mesh(Workspace::get().put("in/mesh.ply", b)); });
}
bool stl(const std::string& b) {
  return expect_clean([&] { load_mesh(Workspace::get().put("in/mesh.stl", b)); });
}
bool obj(const std::string& b) {
  return expect_clean([&] { load_mesh(Workspace::get().put("in/mesh.obj", b)); });
}
bool off(const std::string& b) {
  return expect_clean([&] { load_mesh(Workspace::get().put("in/mesh.off", b)); });
}
bool urdf(const std::string& b) {
  return expect_clean([&] { KinematicChain::from_urdf(Workspace::get().put("in/robot.urdf", b), "", ""); });
}
bool cell_yaml(const std::string& b) {
  return expect_clean([&] { load_cell(Workspace::get().put("robots/fuzz.cell.yaml", b)); });
}
bool calibration_yaml(const std::string& b) {
  return expect_clean([&] { load_sensor_calibration(Workspace::get().put("robots/fuzz.calib.yaml", b)); });
}
bool object_yaml(const std::string& b) {
  return expect_clean([&] { load_object_model(Workspace::get().put("objects/t_part/fuzz.object.yaml", b)); });
}
bool grasps_yaml(const std::string& b) {
  return expect_clean([&] { load_grasp_database(Workspace::get().put("in/grasps.yaml", b)); });
}
bool scan_yaml(const std::string& b) {
  Workspace::get().put("scan/scan.yaml", b);
  return expect_clean([&] { load_scan(Workspace::get().path("scan").string()); });
}
bool dataset_yaml(const std::string& b) {
  const Workspace& w = Workspace::get();
  w.put("dataset/dataset.yaml", b);
  std::error_code ec;
  if (!fs::exists(w.path("dataset/0000"), ec)) fs::copy(w.path("scan"), w.path("dataset/0000"), ec);
  return expect_clean([&] {
    const ScanSet set = ScanSet::open(w.path("dataset").string(), w.cell());
    for (size_t i = 0; i < set.size(); ++i) set.load(i);
  });
}
bool bop_mapping(const std::string& b) {
  return expect_clean([&] { load_bop_mapping(Workspace::get().put("in/binpick_mapping.yaml", b)); });
}
// A scene's camera file; the scene is then read image by image as bench would.
bool bop_json(const std::string& b) {
  const Workspace& w = Workspace::get();
  const std::string scene = w.path("bop/fuzz").string();
  std::error_code ec;
  if (!fs::exists(scene, ec)) fs::copy(w.path("bop/000001"), scene, fs::copy_options::recursive, ec);
  w.put("bop/fuzz/scene_camera.json", b);
  return expect_clean([&] {
    const BopScene s = load_bop_scene(scene);
    const BopMapping m = load_bop_mapping(w.path("bop/binpick_mapping.yaml").string());
    bool all = true;
    for (int id : s.image_ids) all = expect_clean([&] { load_bop_scan(s, id, m, Pose::Identity()); }) && all;
    if (!all || !s.skipped.empty()) throw InputError(scene, "", "an image was refused");
  });
}
bool depth_png(const std::string& b) {
  return expect_clean([&] { bench_internal::read_depth_png(Workspace::get().put("in/depth.png", b)); });
}
bool pose_csv(const std::string& b) {
  return expect_clean([&] { parse_pose_log(b, "poses.csv"); });
}
bool attempts_csv(const std::string& b) {
  return expect_clean([&] { parse_attempts_csv(b, "attempts.csv"); });
}
bool bt(const std::string& b) {
  const Workspace& w = Workspace::get();
  return expect_clean([&] { BinMap::load(w.put("in/map.bt", b), w.cell().bin); });
}
// An octomap from another program, in the base frame.
bool octomap_bt(const std::string& b) {
  const Workspace& w = Workspace::get();
  return expect_clean([&] { BinMap::from_octomap(w.put("in/scene.bt", b), w.cell().bin, BinMap::Frame::kBase); });
}
// A robot collision mesh through assimp, named by a URDF next to it.
bool robot_mesh(const std::string& b, const char* ext) {
  const Workspace& w = Workspace::get();
  const std::string file = std::string("link.") + ext;
  w.put("in/" + file, b);
  const std::string urdf = w.put("in/mesh_robot.urdf",
                                 "<robot name=\"m\"><link name=\"a\"/><link name=\"b\"><collision><geometry><mesh filename=\"" +
                                     file + "\"/></geometry></collision></link><joint name=\"j\" type=\"revolute\">"
                                            "<parent link=\"a\"/><child link=\"b\"/><axis xyz=\"0 0 1\"/><limit lower=\"-1\" "
                                            "upper=\"1\" velocity=\"1\" effort=\"1\"/></joint></robot>");
  return expect_clean([&] { KinematicChain::from_urdf(urdf); });
}
bool robot_dae(const std::string& b) { return robot_mesh(b, "dae"); }
bool robot_stl(const std::string& b) { return robot_mesh(b, "stl"); }
bool robot_obj(const std::string& b) { return robot_mesh(b, "obj"); }
bool srdf(const std::string& b) {
  const Workspace& w = Workspace::get();
  return expect_clean([&] { read_srdf(w.put("in/robot.srdf", b), *w.cell().robot); });
}
// The log as `log info` and `log export` read it.
bool sqlite_log(const std::string& b) {
  const Workspace& w = Workspace::get();
  const std::string path = w.put("in/log.sqlite", b);
  std::error_code ec;
  for (const char* side : {"-wal", "-shm", "-journal"}) fs::remove(path + side, ec);
  return expect_clean([&] {
    const ExperienceLog log = ExperienceLog::open(path, ExperienceLog::Mode::ReadOnly);
    (void)log.count();
    (void)log.attempts();
    (void)log.picks();
    (void)log.pick_totals();
    (void)log.outcome_counts();
  });
}

}  // namespace

const std::vector<NamedTarget>& targets() {
  static const std::vector<NamedTarget> all = {
      {"pcd", pcd},
      {"ply_cloud", ply_cloud},
      {"ply_mesh", ply_mesh},
      {"stl", stl},
      {"obj", obj},
      {"off", off},
      {"urdf", urdf},
      {"cell_yaml", cell_yaml},
      {"calibration_yaml", calibration_yaml},
      {"object_yaml", object_yaml},
      {"grasps_yaml", grasps_yaml},
      {"scan_yaml", scan_yaml},
      {"dataset_yaml", dataset_yaml},
      {"bop_mapping", bop_mapping},
      {"bop_json", bop_json},
      {"depth_png", depth_png},
      {"pose_csv", pose_csv},
      {"attempts_csv", attempts_csv},
      {"bt", bt},
      {"octomap_bt", octomap_bt},
      {"robot_dae", robot_dae},
      {"robot_stl", robot_stl},
      {"robot_obj", robot_obj},
      {"srdf", srdf},
      {"sqlite_log", sqlite_log},
  };
  return all;
}

Target find_target(const std::string& name) {
  for (const NamedTarget& t : targets()) {
    if (name == t.name) return t.run;
  }
  return nullptr;
}

}  // namespace binpick::fuzz
