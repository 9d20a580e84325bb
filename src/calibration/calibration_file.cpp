#include "binpick/calibration/calibration_file.h"

#include "binpick/core/error.h"
#include "core/atomic_file.h"
#include "core/yaml_reader.h"

namespace binpick {

const char* to_string(SensorMount mount) { return mount == SensorMount::Hand ? "hand" : "fixed"; }

SensorCalibration load_sensor_calibration(const std::string& path, std::vector<std::string>* warnings) {
  const yaml::Node root = yaml::Node::load_file(path);
  SensorCalibration c;
  const yaml::Node mount = root["mount"];
  const std::string m = mount.str();
  if (m == "hand") {
    c.mount = SensorMount::Hand;
    c.sensor_pose = root["flange_from_sensor"].pose(warnings, 2.0);
  } else if (m == "fixed") {
    c.mount = SensorMount::Fixed;
    c.sensor_pose = root["base_from_sensor"].pose(warnings, 20.0);
  } else {
    mount.fail("mount must be 'hand' or 'fixed', got '" + m + "'");
  }
  const char* target_key = c.mount == SensorMount::Hand ? "base_from_target" : "flange_from_target";
  if (auto t = root.optional(target_key)) c.target_pose = t->pose(warnings, 20.0);
  if (auto p = root.optional("provenance")) {
    for (const std::string& k : p->keys()) {
      const yaml::Node v = (*p)[k];
      if (k == "method") {
        c.method = v.str();
      } else if (k == "source") {
        c.source = v.str();
      } else if (k == "date") {
        c.date = v.str();
      } else {
        c.figures[k] = v.num();
      }
    }
  }
  root.check_keys();
  return c;
}

void save_sensor_calibration(const SensorCalibration& c, const std::string& path) {
  YAML::Emitter out;
  out.SetDoublePrecision(17);
  out << YAML::BeginMap;
  out << YAML::Key << "mount" << YAML::Value << to_string(c.mount);
  out << YAML::Key << (c.mount == SensorMount::Hand ? "flange_from_sensor" : "base_from_sensor") << YAML::Value;
  yaml::emit_pose(out, c.sensor_pose);
  if (c.target_pose) {
    out << YAML::Key << (c.mount == SensorMount::Hand ? "base_from_target" : "flange_from_target") << YAML::Value;
    yaml::emit_pose(out, *c.target_pose);
  }
  out << YAML::Key << "provenance" << YAML::Value << YAML::BeginMap;
  out << YAML::Key << "method" << YAML::Value << c.method;
  if (!c.source.empty()) out << YAML::Key << "source" << YAML::Value << c.source;
  if (!c.date.empty()) out << YAML::Key << "date" << YAML::Value << c.date;
  for (const auto& [k, v] : c.figures) out << YAML::Key << k << YAML::Value << yaml::number(v);
  out << YAML::EndMap << YAML::EndMap;
  write_file_atomically(path, std::string(out.c_str()) + "\n");
}

}  // namespace binpick
