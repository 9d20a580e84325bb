#include "binpick/kinematics/robot_check.h"
#include "binpick/kinematics/srdf.h"

#include <chrono>
#include <cmath>
#include <cstdio>
#include <nlohmann/json.hpp>
#include <random>
#include <sstream>

#include "binpick/core/error.h"
#include "binpick/kinematics/ik_solver.h"
#include "binpick/kinematics/numeric_ik.h"

namespace binpick {
namespace {

const char* type_name(JointType t) {
  switch (t) {
    case JointType::kRevolute: return "revolute";
    case JointType::kContinuous: return "continuous";
    case JointType::kPrismatic: return "prismatic";
  }
  return "?";
}

nlohmann::json finite_or_null(double v) { return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json(nullptr); }

}  // namespace

RobotCheckReport check_robot(const std::string& urdf_path, const RobotCheckOptions& options) {
  if (options.samples < 1 || options.samples > 10000000) {
    throw InputError("--samples", "", "must be in [1, 10000000], got " + std::to_string(options.samples));
  }
  UrdfOptions urdf_options;
  urdf_options.base_link = options.base_link;
  urdf_options.tip_link = options.tip_link;
  urdf_options.package_path = options.package_path;
  urdf_options.collision = options.collision;
  urdf_options.allow_missing_meshes = true;
  const KinematicChain chain = KinematicChain::from_urdf(urdf_path, urdf_options);
  RobotCheckReport r;
  RobotCollisionSummary& c = r.collision;
  c.mode = to_string(chain.collision_mode());
  for (const LinkInfo& l : chain.links()) {
    c.shapes += static_cast<int>(l.collision.size());
    if (!l.moving || l.frame_only) continue;
    ++c.moving_links;
    if (!l.collision.empty()) ++c.links_with_geometry;
  }
  c.meshes_loaded = chain.meshes_loaded();
  for (const MissingMesh& m : chain.missing_meshes()) c.missing.push_back(m.uri);
  if (!options.srdf.empty()) c.disabled_pairs = static_cast<int>(read_srdf(options.srdf, chain).disabled.size());
  r.urdf = urdf_path;
  r.robot_name = chain.robot_name();
  r.base_link = chain.base_link();
  r.tip_link = chain.tip_link();
  r.joints = chain.joints();
  r.warnings = chain.warnings();
  std::string why_not;
  r.opw = derive_opw_parameters(chain, &why_not);
  r.opw_rejection = why_not;
  std::unique_ptr<IkSolver> ik;
  if (r.opw) {
    ik = std::make_unique<OpwIk>(chain, *r.opw);
  } else {
    ik = std::make_unique<NumericIk>(chain);
  }
  r.ik = ik->name();
  r.samples = options.samples;

  std::mt19937_64 rng(options.seed);
  std::vector<JointVector> solutions;
  double total_us = 0;
  long long total_solutions = 0;
  for (int s = 0; s < options.samples; ++s) {
    const JointVector q = random_configuration(chain, rng);
    const Pose goal = chain.fk(q);
    const auto t0 = std::chrono::steady_clock::now();
    const int n = ik->solve(goal, &solutions);
    const auto t1 = std::chrono::steady_clock::now();
    total_us += std::chrono::duration<double, std::micro>(t1 - t0).count();
    total_solutions += n;
    if (n > 0) ++r.successes;
    bool found = false;
    for (const JointVector& sol : solutions) {
      const Pose p = chain.fk(sol);
      r.max_position_error_m = std::max(r.max_position_error_m, translation_distance(goal, p));
      r.max_rotation_error_rad = std::max(r.max_rotation_error_rad, rotation_distance(goal, p));
      if ((sol - q).cwiseAbs().maxCoeff() < 1e-6) found = true;
    }
    if (found) ++r.generator_found;
  }
  r.ik_success_rate = static_cast<double>(r.successes) / r.samples;
  r.mean_ik_us = total_us / r.samples;
  r.mean_solutions = static_cast<double>(total_solutions) / r.samples;
  const bool accurate = r.max_position_error_m <= RobotCheckReport::kPositionTolerance &&
                        r.max_rotation_error_rad <= RobotCheckReport::kRotationTolerance;
  // The analytic solver must find every branch; the numeric one is judged on accuracy
  // (its solve rate is reported, see numeric_ik.h for the trade-off).
  if (r.ik == "opw") {
    r.passed = accurate && r.successes == r.samples && r.generator_found == r.samples;
  } else {
    r.passed = accurate && r.successes > 0;
  }
  return r;
}

std::string robot_check_text(const RobotCheckReport& r) {
  std::ostringstream out;
  char buf[256];
  out << "robot " << (r.robot_name.empty() ? "(unnamed)" : r.robot_name) << " from " << r.urdf << "\n";
  out << "chain " << r.base_link << " -> " << r.tip_link << ", " << r.joints.size() << " joints\n";
  for (const JointInfo& j : r.joints) {
    if (j.type == JointType::kPrismatic) {
      std::snprintf(buf, sizeof buf, "  %-12s %-10s [%.4f, %.4f] m, %.3f m/s\n", j.name.c_str(), type_name(j.type),
                    j.lower, j.upper, j.max_velocity);
    } else {
      std::snprintf(buf, sizeof buf, "  %-12s %-10s [%.2f, %.2f] deg, %.1f deg/s\n", j.name.c_str(), type_name(j.type),
                    j.lower * 180 / M_PI, j.upper * 180 / M_PI, j.max_velocity * 180 / M_PI);
    }
    out << buf;
  }
  out << "ik: " << r.ik << "\n";
  if (r.opw) {
    const OpwParameters& p = *r.opw;
    std::snprintf(buf, sizeof buf, "  a1 %.6g  a2 %.6g  b %.6g  c1 %.6g  c2 %.6g  c3 %.6g  c4 %.6g (m)\n", p.a1, p.a2,
                  p.b, p.c1, p.c2, p.c3, p.c4);
    out << buf << "  offsets";
    for (double o : p.offsets) {
      std::snprintf(buf, sizeof buf, " %.6g", o);
      out << buf;
    }
    out << " (rad)\n  signs  ";
    for (double s : p.signs) out << " " << (s > 0 ? "+1" : "-1");
    out << "\n";
  } else {
    out << "  not OPW: " << r.opw_rejection << "\n";
  }
  std::snprintf(buf, sizeof buf,
                "round trips: %d samples, solved %.2f%%, generating configuration found %.2f%%, %.2f solutions/pose\n",
                r.samples, 100.0 * r.ik_success_rate, 100.0 * r.generator_found / r.samples, r.mean_solutions);
  out << buf;
  std::snprintf(buf, sizeof buf, "max error %.3g m, %.3g rad; mean IK time %.3f us\n", r.max_position_error_m,
                r.max_rotation_error_rad, r.mean_ik_us);
  out << buf;
  const RobotCollisionSummary& c = r.collision;
  std::snprintf(buf, sizeof buf,
                "collision: %d of %d moving links with geometry, %d shapes, %d meshes loaded (as %s), %d disabled pairs, "
                "%zu missing\n",
                c.links_with_geometry, c.moving_links, c.shapes, c.meshes_loaded, c.mode.c_str(), c.disabled_pairs,
                c.missing.size());
  out << buf;
  for (const std::string& w : r.warnings) out << "warning: " << w << "\n";
  out << (r.passed ? "PASS" : "FAIL") << "\n";
  return out.str();
}

std::string robot_check_json(const RobotCheckReport& r) {
  nlohmann::json j;
  j["urdf"] = r.urdf;
  j["robot"] = r.robot_name;
  j["base_link"] = r.base_link;
  j["tip_link"] = r.tip_link;
  j["dof"] = r.joints.size();
  nlohmann::json joints = nlohmann::json::array();
  for (const JointInfo& ji : r.joints) {
    joints.push_back({{"name", ji.name},
                      {"type", type_name(ji.type)},
                      {"lower", finite_or_null(ji.lower)},
                      {"upper", finite_or_null(ji.upper)},
                      {"max_velocity", ji.max_velocity}});
  }
  j["joints"] = joints;
  j["ik"] = r.ik;
  if (r.opw) {
    const OpwParameters& p = *r.opw;
    j["opw"] = {{"a1", p.a1}, {"a2", p.a2}, {"b", p.b}, {"c1", p.c1}, {"c2", p.c2}, {"c3", p.c3}, {"c4", p.c4},
                {"offsets", p.offsets}, {"signs", p.signs}};
  } else {
    j["opw"] = nullptr;
    j["opw_rejection"] = r.opw_rejection;
  }
  j["samples"] = r.samples;
  j["ik_success_rate"] = r.ik_success_rate;
  j["generator_found_rate"] = static_cast<double>(r.generator_found) / r.samples;
  j["mean_solutions"] = r.mean_solutions;
  j["max_position_error_m"] = r.max_position_error_m;
  j["max_rotation_error_rad"] = r.max_rotation_error_rad;
  j["mean_ik_us"] = r.mean_ik_us;
  const RobotCollisionSummary& c = r.collision;
  j["collision"] = {{"mode", c.mode},
                    {"moving_links", c.moving_links},
                    {"links_with_geometry", c.links_with_geometry},
                    {"meshes_loaded", c.meshes_loaded},
                    {"shapes", c.shapes},
                    {"disabled_pairs", c.disabled_pairs},
                    {"missing", c.missing}};
  j["warnings"] = r.warnings;
  j["passed"] = r.passed;
  return j.dump(2);
}

}  // namespace binpick
