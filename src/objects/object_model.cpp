#include "binpick/objects/object_model.h"

#include <filesystem>

#include "binpick/core/error.h"
#include "core/yaml_reader.h"

namespace binpick {
namespace fs = std::filesystem;

Eigen::Vector3d ObjectModel::mesh_min() const {
  Eigen::Vector3d lo = Eigen::Vector3d::Constant(std::numeric_limits<double>::infinity());
  for (const auto& v : mesh->vertices) lo = lo.cwiseMin(v);
  return lo;
}

Eigen::Vector3d ObjectModel::mesh_max() const {
  Eigen::Vector3d hi = Eigen::Vector3d::Constant(-std::numeric_limits<double>::infinity());
  for (const auto& v : mesh->vertices) hi = hi.cwiseMax(v);
  return hi;
}

std::string find_object_file(const std::string& name_or_path, const std::vector<std::string>& dirs,
                             const std::string& source) {
  if (fs::is_regular_file(name_or_path)) return name_or_path;
  std::string tried;
  for (const std::string& d : dirs) {
    if (d.empty()) continue;
    const fs::path p = fs::path(d) / name_or_path / "object.yaml";
    if (fs::is_regular_file(p)) return p.string();
    tried += (tried.empty() ? "" : ", ") + p.string();
  }
  throw InputError(source, "", "unknown object '" + name_or_path + "' (looked for " + tried + ")");
}

ObjectModel load_object_model(const std::string& object_yaml, std::vector<std::string>* warnings) {
  const yaml::Node root = yaml::Node::load_file(object_yaml);
  const fs::path dir = fs::path(object_yaml).parent_path();
  ObjectModel m;
  m.name = root["name"].str();
  if (m.name.empty()) root["name"].fail("object name must not be empty");
  if (root.has("description")) m.description = root["description"].str();
  m.mass_kg = root["mass_kg"].num_in(1e-4, 1000.0, "kg");
  if (root.has("symmetry")) m.symmetry = root["symmetry"].str();

  const yaml::Node mesh_key = root["mesh"];
  m.mesh_path = (dir / mesh_key.str()).string();
  try {
    m.mesh = load_mesh(m.mesh_path);
  } catch (const InputError& e) {
    mesh_key.fail(e.what());
  }
  const double extent = (m.mesh_max() - m.mesh_min()).norm();
  if (extent > 2.0) {
    mesh_key.fail("mesh is " + std::to_string(extent) + " across: meshes are in metres (is it in millimetres?)");
  }

  const yaml::Node grasps_key = root["grasps"];
  m.grasps_path = (dir / grasps_key.str()).string();
  m.grasps = load_grasp_database(m.grasps_path, warnings);
  if (m.grasps.object != m.name) {
    grasps_key.fail("grasp database " + m.grasps_path + " is for object '" + m.grasps.object + "', not '" + m.name + "'");
  }
  root.check_keys();
  return m;
}

}  // namespace binpick
