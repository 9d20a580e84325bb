// `binpick robot check`: loads a URDF, tells which IK applies, and measures it with random
// forward -> inverse round trips inside the joint limits.
//
// For each sample q (drawn with random_configuration from a std::mt19937_64 seeded with
// `seed`), the tip pose T = fk(q) is solved; a sample succeeds when the solver returns at
// least one configuration, and every returned configuration's pose error against T enters
// the maxima. For the analytic solver `generator_found` also counts samples whose q is
// among the solutions (all branches must be found).
//
//   RobotCheckReport r = check_robot("robots/kr5_sixx_r650.urdf", {});
//   std::cout << robot_check_text(r);
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "binpick/kinematics/kinematic_chain.h"
#include "binpick/kinematics/opw.h"

namespace binpick {

struct RobotCheckOptions {
  std::string base_link;  // empty: the URDF's root
  std::string tip_link;   // empty: the single leaf
  int samples = 1000;
  std::uint64_t seed = 1;
  // Collision meshes: where package:// URIs are looked up, and how meshes are tested. A
  // mesh that cannot be found or read is reported (collision.missing), not an error.
  std::vector<std::string> package_path;
  LinkCollision collision = LinkCollision::kConvexHull;
  std::string srdf;  // optional MoveIt SRDF: its disabled pairs are counted and checked
};

// The collision model of the chain, as `robot check --json` prints it under "collision".
struct RobotCollisionSummary {
  std::string mode;             // "convex" or "mesh"
  int moving_links = 0;         // links below the first joint that the URDF gives a body
  int links_with_geometry = 0;  // of those, with at least one collision shape
  int meshes_loaded = 0;
  int shapes = 0;               // collision shapes on the chain
  int disabled_pairs = 0;       // from the SRDF
  std::vector<std::string> missing;  // URIs of meshes not loaded
};

struct RobotCheckReport {
  std::string urdf;
  std::string robot_name;
  std::string base_link, tip_link;
  std::vector<JointInfo> joints;
  std::string ik;  // "opw" or "numeric"
  std::optional<OpwParameters> opw;
  std::string opw_rejection;  // why the chain is not OPW (when ik == "numeric")
  int samples = 0;
  int successes = 0;
  int generator_found = 0;
  double ik_success_rate = 0;
  double max_position_error_m = 0;
  double max_rotation_error_rad = 0;
  double mean_ik_us = 0;
  double mean_solutions = 0;
  RobotCollisionSummary collision;
  std::vector<std::string> warnings;
  // Every returned solution reproduced its pose to within these.
  static constexpr double kPositionTolerance = 1e-6;   // m
  static constexpr double kRotationTolerance = 1e-6;   // rad
  // The verdict: solutions accurate, and (analytic IK) every sample solved and its
  // generating configuration found.
  bool passed = false;
};

// Throws InputError for a bad URDF or bad options (samples < 1).
RobotCheckReport check_robot(const std::string& urdf_path, const RobotCheckOptions& options);

std::string robot_check_text(const RobotCheckReport& report);
std::string robot_check_json(const RobotCheckReport& report);  // one JSON object, pretty-printed

}  // namespace binpick
