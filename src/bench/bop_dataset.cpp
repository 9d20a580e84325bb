#include "binpick/bench/bop_dataset.h"

#include <yaml-cpp/yaml.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <random>

#include "bench/depth_png.h"
#include "binpick/core/error.h"
#include "core/atomic_file.h"
#include "core/input_file.h"
#include "core/yaml_reader.h"

namespace binpick {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

json read_json(const std::string& path) {
  const std::string text = read_input_file(path, kMaxTextBytes);
  try {
    return json::parse(text);
  } catch (const json::parse_error& e) {
    throw InputError(path, "byte " + std::to_string(e.byte), std::string("not valid JSON: ") + e.what());
  } catch (const json::exception& e) {
    // e.g. a number that overflows a double (1e400)
    throw InputError(path, "", std::string("not valid JSON: ") + e.what());
  }
}

// A value in [lo, hi] that BOP states in `unit`; what a value outside most likely means
// is named (metres for millimetres, a scaled depth).
void check_range(double v, double lo, double hi, const std::string& file, const std::string& where, const char* unit,
                 const char* likely) {
  if (v >= lo && v <= hi) return;
  char buf[300];
  std::snprintf(buf, sizeof buf, "%.6g is outside [%g, %g] %s%s%s", v, lo, hi, unit, likely[0] ? ": " : "", likely);
  throw InputError(file, where, buf);
}

// `n` numbers at key `key` of `j`; the error names file and key path.
std::vector<double> numbers(const json& j, const char* key, size_t n, const std::string& file, const std::string& where) {
  const std::string at = where + "." + key;
  if (!j.contains(key)) throw InputError(file, at, "missing key");
  const json& v = j.at(key);
  if (!v.is_array() || v.size() != n) throw InputError(file, at, "must be a list of " + std::to_string(n) + " numbers");
  std::vector<double> out;
  for (const json& x : v) {
    if (!x.is_number() || !std::isfinite(x.get<double>())) throw InputError(file, at, "must hold finite numbers");
    out.push_back(x.get<double>());
  }
  return out;
}

// A rotation from 9 row-major numbers, checked for orthonormality (BOP files hold them to
// about 1e-6; a transposed or scaled matrix is an error, not something to repair).
Eigen::Matrix3d rotation(const std::vector<double>& r, const std::string& file, const std::string& where) {
  Eigen::Matrix3d m;
  m << r[0], r[1], r[2], r[3], r[4], r[5], r[6], r[7], r[8];
  const double err = (m * m.transpose() - Eigen::Matrix3d::Identity()).cwiseAbs().maxCoeff();
  if (err > 1e-4 || m.determinant() < 0) {
    throw InputError(file, where, "is not a rotation matrix (R R^T - I has an entry of " + std::to_string(err) + ")");
  }
  // Re-orthonormalise the few 1e-6 of rounding in the file.
  return Eigen::Quaterniond(m).normalized().toRotationMatrix();
}

Pose pose_mm(const json& j, const char* r_key, const char* t_key, const std::string& file, const std::string& where) {
  Pose p = Pose::Identity();
  p.linear() = rotation(numbers(j, r_key, 9, file, where), file, where + "." + r_key);
  const auto t = numbers(j, t_key, 3, file, where);
  p.translation() = Eigen::Vector3d(t[0], t[1], t[2]) / 1000.0;
  return p;
}

int parse_id(const std::string& key) {
  size_t used = 0;
  int id = -1;
  try {
    id = std::stoi(key, &used);
  } catch (const std::exception&) {
    return -1;
  }
  return used == key.size() && id >= 0 ? id : -1;
}

std::string image_key(int id) { return std::to_string(id); }

// The scene directory's own name ("000001"), however the path was written.
std::string scene_name(const std::string& dir) {
  fs::path p = fs::path(dir).lexically_normal();
  if (p.filename().empty()) p = p.parent_path();
  return p.filename().string();
}

// FNV-1a: a hash of the scene's name that is the same on every platform and run.
std::uint32_t stable_hash(const std::string& text) {
  std::uint32_t h = 2166136261u;
  for (unsigned char c : text) h = (h ^ c) * 16777619u;
  return h;
}

}  // namespace

// ---------------------------------------------------------------------------------------
// Mapping

BopMapping load_bop_mapping(const std::string& path) {
  const yaml::Node root = yaml::Node::load_file(path);
  BopMapping m;
  m.source = path;
  const yaml::Node objects = root["objects"];
  if (!objects.is_map() || objects.keys().empty()) objects.fail("must map BOP object ids to binpick objects, e.g. {1: t_part}");
  for (const std::string& key : objects.keys()) {
    const int id = parse_id(key);
    if (id < 1) objects.fail("'" + key + "' is not a BOP object id (an integer >= 1)");
    m.objects[id] = objects[key].str();
  }
  if (auto ig = root.optional("ignore_objects")) {
    for (size_t i = 0; i < ig->size(); ++i) m.ignore_objects.insert(static_cast<int>(ig->at(i).integer_in(1, 1000000)));
  }
  std::vector<std::string> warnings;
  if (auto w = root.optional("base_from_world")) m.base_from_world = w->pose(&warnings);
  if (auto c = root.optional("base_from_camera")) m.base_from_camera = c->pose(&warnings);
  if (auto f = root.optional("min_visible_fraction")) m.min_visible_fraction = f->num_in(0, 1, "");
  if (auto n = root.optional("estimate_noise")) {
    if (auto t = n->optional("translation_mm")) m.translation_noise_mm = t->num_in(0, 100, "mm");
    if (auto r = n->optional("rotation_deg")) m.rotation_noise_deg = r->num_in(0, 180, "deg");
    if (auto s = n->optional("seed")) m.noise_seed = static_cast<std::uint64_t>(s->integer_in(0, 1LL << 62));
  }
  if (auto mi = root.optional("models_info")) {
    const fs::path p = fs::path(path).parent_path() / mi->str();
    m.models_info = p.lexically_normal().string();
  }
  root.check_keys();
  return m;
}

void save_bop_mapping(const std::string& path, const BopMapping& m) {
  YAML::Emitter out;
  out << YAML::BeginMap;
  out << YAML::Key << "objects" << YAML::Value << YAML::Flow << YAML::BeginMap;
  for (const auto& [id, name] : m.objects) out << YAML::Key << id << YAML::Value << name;
  out << YAML::EndMap;
  if (!m.ignore_objects.empty()) {
    out << YAML::Key << "ignore_objects" << YAML::Value << YAML::Flow << YAML::BeginSeq;
    for (int id : m.ignore_objects) out << id;
    out << YAML::EndSeq;
  }
  out << YAML::Key << "base_from_world" << YAML::Value;
  yaml::emit_pose(out, m.base_from_world);
  if (m.base_from_camera) {
    out << YAML::Key << "base_from_camera" << YAML::Value;
    yaml::emit_pose(out, *m.base_from_camera);
  }
  out << YAML::Key << "min_visible_fraction" << YAML::Value << yaml::number(m.min_visible_fraction);
  if (m.translation_noise_mm > 0 || m.rotation_noise_deg > 0) {
    out << YAML::Key << "estimate_noise" << YAML::Value << YAML::Flow << YAML::BeginMap;
    out << YAML::Key << "translation_mm" << YAML::Value << yaml::number(m.translation_noise_mm);
    out << YAML::Key << "rotation_deg" << YAML::Value << yaml::number(m.rotation_noise_deg);
    out << YAML::Key << "seed" << YAML::Value << m.noise_seed << YAML::EndMap;
  }
  if (!m.models_info.empty()) {
    out << YAML::Key << "models_info" << YAML::Value
        << fs::path(m.models_info).lexically_relative(fs::path(path).parent_path()).string();
  }
  out << YAML::EndMap;
  write_file_atomically(path, std::string("# BOP object ids and camera placement for binpick (README, \"BOP datasets\").\n") +
                                  out.c_str() + "\n");
}

// ---------------------------------------------------------------------------------------
// Scenes

BopScene load_bop_scene(const std::string& dir) {
  BopScene scene;
  scene.dir = dir;
  const std::string cam_file = (fs::path(dir) / "scene_camera.json").string();
  const std::string gt_file = (fs::path(dir) / "scene_gt.json").string();
  const std::string info_file = (fs::path(dir) / "scene_gt_info.json").string();
  const json cams = read_json(cam_file);
  const json gts = read_json(gt_file);
  const bool has_info = fs::exists(info_file);
  const json infos = has_info ? read_json(info_file) : json::object();
  if (!cams.is_object()) throw InputError(cam_file, "", "must be an object keyed by image id");
  if (!gts.is_object()) throw InputError(gt_file, "", "must be an object keyed by image id");

  for (const auto& [key, cam] : cams.items()) {
    const int id = parse_id(key);
    if (id < 0) {
      scene.skipped.emplace_back(-1, cam_file + ": key '" + key + "' is not an image id");
      continue;
    }
    if (!gts.contains(key)) {
      scene.skipped.emplace_back(id, cam_file + " has image " + key + " but " + gt_file + " does not");
      continue;
    }
    try {
      BopImage im;
      im.id = id;
      const auto k = numbers(cam, "cam_K", 9, cam_file, key);
      im.fx = k[0];
      im.cx = k[2];
      im.fy = k[4];
      im.cy = k[5];
      if (!(im.fx > 0 && im.fy > 0)) throw InputError(cam_file, key + ".cam_K", "focal lengths must be positive");
      if (!cam.contains("depth_scale") || !cam["depth_scale"].is_number() || !(cam["depth_scale"].get<double>() > 0)) {
        throw InputError(cam_file, key + ".depth_scale", "must be a positive number (mm per depth unit)");
      }
      im.depth_scale = cam["depth_scale"].get<double>();
      // BOP datasets use 0.1 to 1 mm per depth unit; 100 or 1000 is a scale in metres.
      check_range(im.depth_scale, 0.001, 10, cam_file, key + ".depth_scale", "mm per depth unit",
                  im.depth_scale > 10 ? "a scale to metres instead of millimetres?" : "");
      if (cam.contains("cam_R_w2c") || cam.contains("cam_t_w2c")) {
        im.camera_from_world = pose_mm(cam, "cam_R_w2c", "cam_t_w2c", cam_file, key);
      }
      const json& list = gts.at(key);
      if (!list.is_array()) throw InputError(gt_file, key, "must be a list of object poses");
      const json* info = nullptr;
      if (has_info) {
        if (!infos.contains(key)) throw InputError(info_file, key, "missing: scene_gt.json has this image");
        info = &infos.at(key);
        if (!info->is_array() || info->size() != list.size()) {
          throw InputError(info_file, key, "must have one entry per scene_gt.json entry (" + std::to_string(list.size()) + ")");
        }
      }
      for (size_t i = 0; i < list.size(); ++i) {
        const std::string where = key + "[" + std::to_string(i) + "]";
        const json& e = list[i];
        if (!e.is_object() || !e.contains("obj_id") || !e["obj_id"].is_number_integer() || e["obj_id"].get<int>() < 1) {
          throw InputError(gt_file, where + ".obj_id", "missing or not an object id (integer >= 1)");
        }
        BopGroundTruth g;
        g.obj_id = e["obj_id"].get<int>();
        g.camera_from_model = pose_mm(e, "cam_R_m2c", "cam_t_m2c", gt_file, where);
        // A part lies in front of the camera, 1 cm to 20 m away (BOP poses are in mm).
        const double z_mm = g.camera_from_model.translation().z() * 1000;
        check_range(z_mm, 10, 20000, gt_file, where + ".cam_t_m2c[2]", "mm",
                    z_mm > 0 && z_mm < 10 ? "a translation in metres instead of millimetres?" : "");
        if (info) {
          const json& f = (*info)[i];
          if (!f.is_object() || !f.contains("visib_fract") || !f["visib_fract"].is_number()) {
            throw InputError(info_file, where + ".visib_fract", "missing or not a number");
          }
          g.visible_fraction = f["visib_fract"].get<double>();
          check_range(g.visible_fraction, 0, 1, info_file, where + ".visib_fract", "", "");
        }
        im.ground_truth.push_back(g);
      }
      scene.images.emplace(id, std::move(im));
      scene.image_ids.push_back(id);
    } catch (const InputError& e) {
      scene.skipped.emplace_back(id, e.what());
    }
  }
  for (const auto& [key, value] : gts.items()) {
    (void)value;
    if (!cams.contains(key)) scene.skipped.emplace_back(parse_id(key), gt_file + " has image " + key + " but " + cam_file + " does not");
  }
  std::sort(scene.image_ids.begin(), scene.image_ids.end());
  return scene;
}

std::string bop_depth_path(const BopScene& scene, int image_id) {
  char name[32];
  std::snprintf(name, sizeof name, "%06d.png", image_id);
  return (fs::path(scene.dir) / "depth" / name).string();
}

Scan load_bop_scan(const BopScene& scene, int image_id, const BopMapping& mapping, const Pose& flange_from_sensor) {
  const auto it = scene.images.find(image_id);
  const std::string gt_file = (fs::path(scene.dir) / "scene_gt.json").string();
  if (it == scene.images.end()) throw InputError(gt_file, image_key(image_id), "no such usable image");
  const BopImage& im = it->second;

  Pose base_from_camera;
  if (im.camera_from_world) {
    base_from_camera = mapping.base_from_world * im.camera_from_world->inverse();
  } else if (mapping.base_from_camera) {
    base_from_camera = *mapping.base_from_camera;
  } else {
    throw InputError(mapping.source, "base_from_camera",
                     "image " + image_key(image_id) + " of " + scene.dir +
                         " has no cam_R_w2c/cam_t_w2c, so the mapping must give base_from_camera");
  }
  for (const BopGroundTruth& g : im.ground_truth) {
    if (!mapping.objects.count(g.obj_id) && !mapping.ignore_objects.count(g.obj_id)) {
      throw InputError(gt_file, image_key(image_id) + ".obj_id",
                       "object id " + std::to_string(g.obj_id) + " is neither in the objects nor in the ignore_objects of " +
                           mapping.source);
    }
  }

  const std::string depth_file = bop_depth_path(scene, image_id);
  const bench_internal::DepthImage depth = bench_internal::read_depth_png(depth_file);
  // The principal point lies inside the image for every real camera; one far outside it
  // means cam_K belongs to another resolution.
  if (im.cx < 0 || im.cx > depth.width || im.cy < 0 || im.cy > depth.height) {
    throw InputError(depth_file, "", "image is " + std::to_string(depth.width) + " x " + std::to_string(depth.height) +
                                         " but cam_K's principal point (" + std::to_string(im.cx) + ", " +
                                         std::to_string(im.cy) + ") lies outside it");
  }

  Scan scan;
  scan.cloud_file = depth_file;
  scan.cloud = bench_internal::cloud_from_depth(depth, im.fx, im.fy, im.cx, im.cy, im.depth_scale);
  if (scan.cloud.finite_count() == 0) throw InputError(depth_file, "", "no pixel has a depth measurement");
  scan.base_from_flange = base_from_camera * flange_from_sensor.inverse();

  // Seeded per image: the same dataset reads the same every time, in any order.
  std::seed_seq seq{static_cast<std::uint32_t>(mapping.noise_seed), static_cast<std::uint32_t>(mapping.noise_seed >> 32),
                    static_cast<std::uint32_t>(image_id), stable_hash(scene_name(scene.dir))};
  std::mt19937_64 rng(seq);
  std::normal_distribution<double> normal(0.0, 1.0);
  for (const BopGroundTruth& g : im.ground_truth) {
    const auto name = mapping.objects.find(g.obj_id);
    if (name == mapping.objects.end()) continue;  // ignored
    ObjectPose truth;
    truth.object = name->second;
    truth.frame = PoseFrame::kSensor;
    truth.pose = g.camera_from_model;
    scan.ground_truth.push_back(truth);
    if (g.visible_fraction >= 0 && g.visible_fraction < mapping.min_visible_fraction) continue;
    ObjectPose estimate = truth;
    estimate.score = g.visible_fraction >= 0 ? g.visible_fraction : 1.0;
    if (mapping.translation_noise_mm > 0 || mapping.rotation_noise_deg > 0) {
      const Eigen::Vector3d dt(normal(rng), normal(rng), normal(rng));
      const Eigen::Vector3d dr(normal(rng), normal(rng), normal(rng));
      Pose noise = Pose::Identity();
      noise.translation() = dt * mapping.translation_noise_mm / 1000.0;
      const Eigen::Vector3d w = dr * mapping.rotation_noise_deg * M_PI / 180.0;
      if (w.norm() > 0) noise.linear() = Eigen::AngleAxisd(w.norm(), w.normalized()).toRotationMatrix();
      estimate.pose = estimate.pose * noise;  // error in the object frame
    }
    scan.estimates.push_back(estimate);
  }
  return scan;
}

std::map<int, Eigen::Vector3d> load_bop_model_sizes(const std::string& path) {
  const json j = read_json(path);
  if (!j.is_object()) throw InputError(path, "", "must be an object keyed by object id");
  std::map<int, Eigen::Vector3d> out;
  for (const auto& [key, v] : j.items()) {
    const int id = parse_id(key);
    if (id < 1) throw InputError(path, key, "is not an object id");
    Eigen::Vector3d s;
    const char* keys[3] = {"size_x", "size_y", "size_z"};
    for (int a = 0; a < 3; ++a) {
      if (!v.contains(keys[a]) || !v[keys[a]].is_number() || !(v[keys[a]].get<double>() > 0)) {
        throw InputError(path, key + "." + keys[a], "missing or not a positive number (mm)");
      }
      s[a] = v[keys[a]].get<double>() / 1000.0;
    }
    out[id] = s;
  }
  return out;
}

}  // namespace binpick
