#include "binpick/bench/scan_set.h"

#include <algorithm>
#include <filesystem>
#include <set>

#include "binpick/bench/bop_dataset.h"
#include "binpick/core/error.h"
#include "core/yaml_reader.h"

namespace binpick {
namespace {

namespace fs = std::filesystem;

struct Entry {
  std::string name;
  std::string path;       // binpick: the scan directory
  int scene = -1;         // BOP: index into scenes
  int image_id = -1;
};

std::vector<fs::path> sorted_subdirs(const fs::path& dir) {
  std::vector<fs::path> out;
  std::error_code ec;
  for (const auto& e : fs::directory_iterator(dir, ec)) {
    if (e.is_directory()) out.push_back(e.path());
  }
  std::sort(out.begin(), out.end());
  return out;
}

// The object names of a scan.yaml's estimates, without reading its cloud.
std::vector<std::string> estimate_objects(const std::string& scan_yaml) {
  std::vector<std::string> out;
  const yaml::Node root = yaml::Node::load_file(scan_yaml);
  if (auto est = root.optional("estimates")) {
    for (size_t i = 0; i < est->size(); ++i) out.push_back(est->at(i)["object"].str());
  }
  return out;
}

}  // namespace

const char* to_string(ScanFormat format) { return format == ScanFormat::kBop ? "bop" : "binpick"; }

struct ScanSet::Impl {
  ScanFormat format = ScanFormat::kBinpick;
  std::string dir;
  std::vector<Entry> entries;
  std::vector<SkippedScan> skipped;
  std::vector<std::string> objects;
  std::string mapping_file;
  BopMapping mapping;
  std::vector<BopScene> scenes;
  Pose flange_from_sensor = Pose::Identity();
};

ScanSet::ScanSet() : impl_(std::make_unique<Impl>()) {}
ScanSet::~ScanSet() = default;
ScanSet::ScanSet(ScanSet&&) noexcept = default;
ScanSet& ScanSet::operator=(ScanSet&&) noexcept = default;

ScanSet ScanSet::open(const std::string& dir, const Cell& cell, const std::string& mapping_path) {
  ScanSet set;
  Impl& s = *set.impl_;
  s.dir = dir;
  // A fixed camera is placed by the cell's calibration (make_pick_scene); the flange pose
  // of its scans does not matter.
  const SensorCalibration& cal = cell.sensor.calibration;
  s.flange_from_sensor = cal.mount == SensorMount::Hand ? cal.sensor_pose : Pose::Identity();
  const fs::path root(dir);
  if (!fs::is_directory(root)) throw InputError(dir, "", "not a directory of scans");

  std::vector<fs::path> scene_dirs;
  if (fs::exists(root / "scene_camera.json")) {
    scene_dirs.push_back(root);
  } else {
    for (const fs::path& d : sorted_subdirs(root)) {
      if (fs::exists(d / "scene_camera.json")) scene_dirs.push_back(d);
    }
  }

  std::set<std::string> objects;
  if (!scene_dirs.empty()) {
    s.format = ScanFormat::kBop;
    if (!mapping_path.empty()) {
      s.mapping_file = mapping_path;
    } else {
      for (const fs::path& candidate : {root / "binpick_mapping.yaml", root.parent_path() / "binpick_mapping.yaml"}) {
        if (fs::exists(candidate)) {
          s.mapping_file = candidate.string();
          break;
        }
      }
      if (s.mapping_file.empty() && scene_dirs.size() == 1 && scene_dirs[0] == root) {
        const fs::path up = root.parent_path().parent_path() / "binpick_mapping.yaml";
        if (fs::exists(up)) s.mapping_file = up.string();
      }
    }
    if (s.mapping_file.empty()) {
      throw InputError(dir, "", "a BOP dataset needs a mapping file (binpick_mapping.yaml here or in the parent "
                                "directory, or --mapping): which BOP object id is which binpick object");
    }
    s.mapping = load_bop_mapping(s.mapping_file);
    for (const auto& [id, name] : s.mapping.objects) objects.insert(name);
    for (const fs::path& d : scene_dirs) {
      const std::string scene_name = d == root ? d.lexically_normal().filename().string() : d.filename().string();
      try {
        BopScene scene = load_bop_scene(d.string());
        for (const auto& [id, reason] : scene.skipped) {
          s.skipped.push_back({scene_name + "/" + (id >= 0 ? std::to_string(id) : std::string("?")), reason});
        }
        const int index = static_cast<int>(s.scenes.size());
        for (int id : scene.image_ids) {
          char name[16];
          std::snprintf(name, sizeof name, "%06d", id);
          s.entries.push_back({scene_name + "/" + name, d.string(), index, id});
        }
        s.scenes.push_back(std::move(scene));
      } catch (const InputError& e) {
        s.skipped.push_back({scene_name, e.what()});
      }
    }
  } else {
    s.format = ScanFormat::kBinpick;
    std::vector<fs::path> scan_dirs;
    if (fs::exists(root / "scan.yaml")) {
      scan_dirs.push_back(root);
    } else if (fs::exists(root / "dataset.yaml")) {
      const yaml::Node index = yaml::Node::load_file((root / "dataset.yaml").string());
      // What the generator records about the run and each scan is for the reader; the
      // keys are known all the same, so that a misspelt one is an error.
      for (const char* key : {"cell", "seed", "resolution", "parts_per_fill"}) (void)index.optional(key);
      const yaml::Node scans = index["scans"];
      for (size_t i = 0; i < scans.size(); ++i) {
        const yaml::Node entry = scans.at(i);
        scan_dirs.push_back(root / entry["dir"].str());
        (void)entry.optional("parts");
        (void)entry.optional("estimates");
      }
      index.check_keys();
    } else {
      for (const fs::path& d : sorted_subdirs(root)) {
        if (fs::exists(d / "scan.yaml")) scan_dirs.push_back(d);
      }
    }
    for (const fs::path& d : scan_dirs) {
      const std::string name = d == root ? d.lexically_normal().filename().string() : d.filename().string();
      try {
        for (const std::string& o : estimate_objects((d / "scan.yaml").string())) objects.insert(o);
        s.entries.push_back({name, d.string(), -1, -1});
      } catch (const InputError& e) {
        s.skipped.push_back({name, e.what()});
      }
    }
  }
  s.objects.assign(objects.begin(), objects.end());
  if (s.entries.empty()) {
    std::string why = s.skipped.empty() ? "no scan directories (scan.yaml) and no BOP scenes (scene_camera.json)"
                                        : "nothing usable; first problem: " + s.skipped.front().reason;
    if (s.skipped.empty()) {
      // A BOP dataset's root: point at its split.
      for (const fs::path& d : sorted_subdirs(root)) {
        for (const fs::path& e : sorted_subdirs(d)) {
          if (fs::exists(e / "scene_camera.json")) {
            throw InputError(dir, "", why + "; " + d.string() + " holds BOP scenes: give that split directory");
          }
        }
      }
    }
    throw InputError(dir, "", why);
  }
  return set;
}

ScanFormat ScanSet::format() const { return impl_->format; }
const std::string& ScanSet::dir() const { return impl_->dir; }
size_t ScanSet::size() const { return impl_->entries.size(); }
const std::string& ScanSet::name(size_t i) const { return impl_->entries.at(i).name; }
const std::vector<SkippedScan>& ScanSet::skipped() const { return impl_->skipped; }
const std::vector<std::string>& ScanSet::object_names() const { return impl_->objects; }
const std::string& ScanSet::mapping_file() const { return impl_->mapping_file; }
const BopMapping* ScanSet::mapping() const { return impl_->format == ScanFormat::kBop ? &impl_->mapping : nullptr; }

Scan ScanSet::load(size_t i) const {
  const Entry& e = impl_->entries.at(i);
  if (impl_->format == ScanFormat::kBinpick) return load_scan(e.path);
  return load_bop_scan(impl_->scenes[static_cast<size_t>(e.scene)], e.image_id, impl_->mapping, impl_->flange_from_sensor);
}

}  // namespace binpick
