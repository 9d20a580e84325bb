#include "binpick/objects/grasp_database.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <set>

#include "binpick/core/error.h"
#include "core/atomic_file.h"
#include "core/yaml_reader.h"

namespace binpick {

const std::vector<std::string>& pose_class_names() {
  static const std::vector<std::string> names = {"+x", "-x", "+y", "-y", "+z", "-z"};
  return names;
}

std::string pose_class(const Pose& base_from_object) {
  // Row 2 of the rotation: the base z axis (up) in object coordinates.
  const Eigen::Vector3d up = base_from_object.linear().row(2).transpose();
  int axis = 0;
  for (int k = 1; k < 3; ++k) {
    if (std::abs(up[k]) > std::abs(up[axis])) axis = k;
  }
  return pose_class_names()[static_cast<size_t>(2 * axis + (up[axis] < 0 ? 1 : 0))];
}

const Grasp* GraspDatabase::find(const std::string& id) const {
  const int i = index_of(id);
  return i < 0 ? nullptr : &grasps[static_cast<size_t>(i)];
}

int GraspDatabase::index_of(const std::string& id) const {
  for (size_t i = 0; i < grasps.size(); ++i) {
    if (grasps[i].id == id) return static_cast<int>(i);
  }
  return -1;
}

namespace {
GraspDatabase grasp_database_from(const yaml::Node& root, std::vector<std::string>* warnings);
}  // namespace

GraspDatabase load_grasp_database(const std::string& path, std::vector<std::string>* warnings) {
  return grasp_database_from(yaml::Node::load_file(path), warnings);
}

GraspDatabase parse_grasp_database(const std::string& text, const std::string& source,
                                   std::vector<std::string>* warnings) {
  return grasp_database_from(yaml::Node::load_string(text, source), warnings);
}

namespace {
GraspDatabase grasp_database_from(const yaml::Node& root, std::vector<std::string>* warnings) {
  GraspDatabase db;
  db.object = root["object"].str();
  if (root.has("priority_set")) db.priority_set = root["priority_set"].str();
  const yaml::Node list = root["grasps"];
  if (list.size() == 0) list.fail("a grasp database needs at least one grasp");
  db.priority_levels = static_cast<int>(root["priority_levels"].integer_in(1, 1000000));
  if (auto pv = root.optional("provenance")) {
    GraspProvenance p;
    p.method = (*pv)["method"].str();
    if (pv->has("source_log")) p.source_log = (*pv)["source_log"].str();
    if (pv->has("attempts")) p.attempts = (*pv)["attempts"].integer_in(0, 1LL << 62);
    if (pv->has("n_crit")) p.n_crit = (*pv)["n_crit"].num_in(0, 1e12, "");
    if (pv->has("p_mean")) p.p_mean = (*pv)["p_mean"].num_in(0, 1, "");
    if (pv->has("date")) p.date = (*pv)["date"].str();
    if (pv->has("parent")) p.parent = (*pv)["parent"].str();
    if (pv->has("fallback")) p.fallback = (*pv)["fallback"].str();
    db.provenance = p;
  }
  std::set<std::string> ids;
  for (size_t i = 0; i < list.size(); ++i) {
    const yaml::Node g = list.at(i);
    Grasp grasp;
    grasp.id = g["id"].str();
    if (grasp.id.empty()) g["id"].fail("grasp id must not be empty");
    if (!ids.insert(grasp.id).second) g["id"].fail("duplicate grasp id '" + grasp.id + "'");
    grasp.tool = g["tool"].str();
    // A grasp is a TCP pose on the part: anything beyond a metre is a unit mistake.
    grasp.object_from_tcp = g["object_from_tcp"].pose(warnings, 1.0);
    const yaml::Node a = g["approach_in_tcp"];
    const Eigen::Vector3d approach = a.vec3();
    const double n = approach.norm();
    if (std::abs(n - 1.0) > kQuaternionNormTolerance) {
      char buf[120];
      std::snprintf(buf, sizeof buf, "approach direction must be a unit vector, got norm %.6g", n);
      a.fail(buf);
    }
    grasp.approach_in_tcp = approach / n;
    grasp.pregrasp_distance = g["pregrasp_distance"].num_in(1e-4, 1.0, "m");
    grasp.priority = static_cast<int>(g["priority"].integer_in(1, db.priority_levels));
    if (auto ps = g.optional("prior_success")) grasp.prior_success = ps->num_in(0.0, 1.0, "");
    if (auto se = g.optional("success_estimate")) grasp.success_estimate = se->num_in(0.0, 1.0, "");
    if (auto ce = g.optional("class_success_estimates")) {
      if (!ce->is_map()) ce->fail("must be a map from pose class (+x, -x, +y, -y, +z, -z) to an estimate");
      const std::vector<std::string>& names = pose_class_names();
      for (const std::string& name : ce->keys()) {
        if (std::find(names.begin(), names.end(), name) == names.end()) {
          (*ce)[name].fail("unknown pose class '" + name + "' (known: +x, -x, +y, -y, +z, -z)");
        }
        grasp.class_success_estimates[name] = (*ce)[name].num_in(0.0, 1.0, "");
      }
    }
    db.grasps.push_back(grasp);
  }
  root.check_keys();
  return db;
}
}  // namespace

void save_grasp_database(const GraspDatabase& db, const std::string& path) {
  write_file_atomically(path, format_grasp_database(db));
}

std::string format_grasp_database(const GraspDatabase& db) {
  YAML::Emitter out;
  out.SetDoublePrecision(17);
  out << YAML::BeginMap;
  out << YAML::Key << "object" << YAML::Value << db.object;
  out << YAML::Key << "priority_set" << YAML::Value << db.priority_set;
  out << YAML::Key << "priority_levels" << YAML::Value << db.priority_levels;
  if (db.provenance) {
    const GraspProvenance& p = *db.provenance;
    out << YAML::Key << "provenance" << YAML::Value << YAML::BeginMap;
    out << YAML::Key << "method" << YAML::Value << p.method;
    out << YAML::Key << "source_log" << YAML::Value << p.source_log;
    out << YAML::Key << "attempts" << YAML::Value << p.attempts;
    out << YAML::Key << "n_crit" << YAML::Value << yaml::number(p.n_crit);
    out << YAML::Key << "p_mean" << YAML::Value << yaml::number(p.p_mean);
    out << YAML::Key << "date" << YAML::Value << p.date;
    out << YAML::Key << "parent" << YAML::Value << p.parent;
    if (!p.fallback.empty()) out << YAML::Key << "fallback" << YAML::Value << p.fallback;
    out << YAML::EndMap;
  }
  out << YAML::Key << "grasps" << YAML::Value << YAML::BeginSeq;
  for (const Grasp& g : db.grasps) {
    out << YAML::BeginMap;
    out << YAML::Key << "id" << YAML::Value << g.id;
    out << YAML::Key << "tool" << YAML::Value << g.tool;
    out << YAML::Key << "object_from_tcp" << YAML::Value;
    yaml::emit_pose(out, g.object_from_tcp);
    out << YAML::Key << "approach_in_tcp" << YAML::Value << YAML::Flow << YAML::BeginSeq << yaml::number(g.approach_in_tcp.x())
        << yaml::number(g.approach_in_tcp.y()) << yaml::number(g.approach_in_tcp.z()) << YAML::EndSeq;
    out << YAML::Key << "pregrasp_distance" << YAML::Value << yaml::number(g.pregrasp_distance);
    out << YAML::Key << "priority" << YAML::Value << g.priority;
    if (g.prior_success) out << YAML::Key << "prior_success" << YAML::Value << yaml::number(*g.prior_success);
    if (g.success_estimate) out << YAML::Key << "success_estimate" << YAML::Value << yaml::number(*g.success_estimate);
    if (!g.class_success_estimates.empty()) {
      out << YAML::Key << "class_success_estimates" << YAML::Value << YAML::Flow << YAML::BeginMap;
      for (const auto& [name, v] : g.class_success_estimates) out << YAML::Key << name << YAML::Value << yaml::number(v);
      out << YAML::EndMap;
    }
    out << YAML::EndMap;
  }
  out << YAML::EndSeq << YAML::EndMap;
  return std::string(out.c_str()) + "\n";
}

void check_grasp_tools(const GraspDatabase& db, const std::vector<std::string>& tools, const std::string& source) {
  for (size_t i = 0; i < db.grasps.size(); ++i) {
    if (std::find(tools.begin(), tools.end(), db.grasps[i].tool) == tools.end()) {
      std::string known;
      for (const auto& t : tools) known += (known.empty() ? "" : ", ") + t;
      throw InputError(source, "grasps[" + std::to_string(i) + "].tool",
                       "unknown tool '" + db.grasps[i].tool + "' (the cell has: " + known + ")");
    }
  }
}

}  // namespace binpick
