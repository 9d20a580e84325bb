// A grasp database: the engineer's set G = {g_1..g_n} for one part type, each grasp
// with a priority pi_alpha (Ellekilde et al., Section II, I1 and I2).
//
// A grasp g is the pose of a tool's TCP relative to the object (object_from_tcp): for a
// parallel gripper the pose just before the jaws close, for a suction cup the pose where
// suction is applied. The tool reaches it by moving along `approach_in_tcp` (a unit
// vector in the TCP frame) from the pre-grasp pose `pregrasp_distance` metres back.
//
// Priorities are integers in [1, priority_levels], 1 the best. The paper's baseline uses
// three levels; a learned database (binpick learn) ranks every grasp, so
// priority_levels = n and the priorities are a ranking.
//
// File format (YAML), see README "Grasp database":
//   object: t_part
//   priority_set: baseline          # name logged with every attempt that uses it
//   priority_levels: 3
//   provenance: {...}               # learned databases only
//   grasps:
//     - id: g001
//       tool: narrow
//       object_from_tcp: {xyz: [0, 0, 0.01], quat_wxyz: [0, 1, 0, 0]}
//       approach_in_tcp: [0, 0, 1]
//       pregrasp_distance: 0.06
//       priority: 1
//       prior_success: 0.8          # optional
//       success_estimate: 0.74      # optional: the learned P-hat* (learned databases); it
//                                   # orders the grasps within a priority level
//       class_success_estimates: {"+z": 0.81, "-z": 0.55}   # optional: P-hat* per pose class
#pragma once

#include <Eigen/Core>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "binpick/core/pose.h"

namespace binpick {

struct Grasp {
  std::string id;
  std::string tool;
  Pose object_from_tcp = Pose::Identity();
  Eigen::Vector3d approach_in_tcp = Eigen::Vector3d::UnitZ();
  double pregrasp_distance = 0.05;  // metres
  int priority = 1;                 // 1 = best
  std::optional<double> prior_success;
  // The learner's Eq. (3) estimate; within a priority level, higher is tried first.
  std::optional<double> success_estimate;
  // The learner's estimate per pose class (pose_class()), learned per class; where a
  // database has them, a pose of that class ranks its grasps by them.
  std::map<std::string, double> class_success_estimates;
};

// The pose class of an object pose: the object axis that points most nearly up in the
// base frame, "+x", "-x", "+y", "-y", "+z" or "-z". A part at rest in a pile lies in one
// of a few stable poses, told apart (in the main) by the side that is up; a grasp can
// work well on one side and badly on another (the paper's future work: learning per
// pose, Section IV-A's Omega_alpha split by how the part lies).
std::string pose_class(const Pose& base_from_object);
// The six names, in a fixed order.
const std::vector<std::string>& pose_class_names();

// Where a learned database came from (Eq. 3 update).
struct GraspProvenance {
  std::string method;       // e.g. "eq3"
  std::string source_log;   // path of the experience log or CSV
  long long attempts = 0;   // N
  double n_crit = 0;        // N_crit
  double p_mean = 0;        // pooled mean P-hat
  std::string date;         // ISO 8601, UTC
  std::string parent;       // priority_set of the database it updated
  std::string fallback;     // Eq. (3) fallback: "pooled", "level" or "prior" (empty: not recorded)
};

struct GraspDatabase {
  std::string object;
  std::string priority_set = "baseline";
  int priority_levels = 3;
  std::vector<Grasp> grasps;
  std::optional<GraspProvenance> provenance;

  // nullptr when absent.
  const Grasp* find(const std::string& id) const;
  // Index into grasps, or -1.
  int index_of(const std::string& id) const;
};

// Loads and validates: unique non-empty ids, unit quaternions (normalised with a
// warning within tolerance), unit approach vectors, priorities in range, priors in
// [0, 1], pre-grasp distances in (0, 1] m. Throws InputError naming file and key.
GraspDatabase load_grasp_database(const std::string& path, std::vector<std::string>* warnings = nullptr);

// The same from text (a database published in the experience store); `source` names it
// in errors.
GraspDatabase parse_grasp_database(const std::string& text, const std::string& source,
                                   std::vector<std::string>* warnings = nullptr);

// Writes the same format; load_grasp_database(save(db)) == db to full precision.
// Writes to a temporary file and renames it, so a crash never leaves half a file.
void save_grasp_database(const GraspDatabase& db, const std::string& path);
// The text save_grasp_database writes.
std::string format_grasp_database(const GraspDatabase& db);

// Throws InputError(source, "grasps[i].tool") when a grasp names a tool not in `tools`.
void check_grasp_tools(const GraspDatabase& db, const std::vector<std::string>& tools, const std::string& source);

}  // namespace binpick
