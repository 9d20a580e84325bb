// One grasp attempt as the pick loop records it in the experience log: the object and
// its estimated pose p, the applicable grasps Omega(p) with the priorities in force, the
// grasp chosen, the policy and priority set that chose it, how planning went, and the
// outcome o(g_alpha, x) of Ellekilde et al., Section IV-A (success = 1, failure = 0)
// with a reason code for failures.
//
// Failure reason codes appear in logs and CSV files as the snake_case of the enumerator
// name ("approach_blocked", "jaw_on_part", "none" for a success).
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "binpick/core/pose.h"

namespace binpick {

enum class FailureReason {
  None,
  NoFeasibleGrasp,
  NoIk,
  NoPath,
  PlanningTimeout,
  ApproachBlocked,
  RetreatBlocked,
  RetreatBlockedByPart,  // the part in the gripper would hit the bin, the pile or the cell on the retreat
  PlaceBlocked,          // no collision-free motion from the lift to the cell's place position with the part
  CollisionDuringExecution,
  ObjectMissed,
  JawOnPart,
  NoSeal,
  ObjectDropped,
  ObjectSlipped,
  Interference,
  PoseEstimateError,
  Other
};

// "none", "no_feasible_grasp", ..., "other".
const char* to_string(FailureReason reason);
// Inverse of to_string (exact, lower case); nullopt for anything else.
std::optional<FailureReason> failure_reason_from_string(std::string_view text);
// Every reason, in enumerator order (for help texts and tests).
const std::vector<FailureReason>& all_failure_reasons();

// One member of Omega(p): a grasp id and the priority it had when the choice was made.
struct CandidateGrasp {
  std::string grasp_id;
  int priority = 0;
};

struct AttemptRecord {
  std::int64_t id = 0;   // assigned by the log
  // Globally unique id made at the cell (new_record_uid(), filled by the log when
  // empty). A record whose uid the log already holds is not stored again, so a batch
  // retried after a lost connection or a crash is never counted twice.
  std::string uid;
  std::string time;      // ISO 8601 UTC; filled by the log when empty
  std::string cell, object;
  Pose base_from_object = Pose::Identity();
  double pose_score = 0;
  std::vector<CandidateGrasp> candidates;  // Omega(p) with the priorities in force
  std::string grasp_id;                    // the grasp chosen
  std::string policy;                      // e.g. "highest_priority"
  std::string priority_set;                // e.g. "baseline", "updated-1"
  std::string planning_status;             // planner's status name, e.g. "solved"
  double planning_time_ms = 0;
  bool success = false;
  FailureReason failure_reason = FailureReason::None;
  double motion_time_s = 0;
  std::string notes;
  // The run the record belongs to, empty for production picks; an experiment's records
  // carry "<run id>/step2/shard<K>of<N>" (or step4), so one store can hold many runs
  // and the shards of one (AttemptFilter::run).
  std::string run;
  // The pick the attempt was recorded with (ExperienceLog::record_pick); 0 when it was
  // recorded alone. Set by the log when it reads the record; ignored when writing.
  std::int64_t pick_id = 0;
};

// One pick of the cell: one scan, what the planner tried, and how it ended. A pick with
// no attempt (no feasible grasp for any part, the budget spent, an empty bin) is a pick
// too, so the cell's pick success rate and picks per hour follow from the log alone.
struct PickRecord {
  std::int64_t id = 0;      // assigned by the log
  std::string uid;          // globally unique, as AttemptRecord::uid
  std::string time;         // ISO 8601 UTC; filled by the log when empty
  std::string cell;
  std::string scan;         // the scan's id (directory, file name or sequence number)
  std::string object;       // of the candidate planned last; empty when none
  std::string priority_set; // of that object's grasp database
  int estimates = 0;        // pose estimates in the scan
  int candidates_tried = 0; // estimates whose grasps were planned
  int attempts = 0;         // grasp attempts logged with the pick
  std::string status;       // the plan's status name (to_string(PlanStatus))
  bool executed = false;    // a trajectory was run
  bool success = false;     // the part left the bin
  // The executed attempt's failure reason, or the plan's (no_feasible_grasp,
  // planning_timeout, ...) when nothing was executed; None on success.
  FailureReason reason = FailureReason::None;
  // Seconds: the scan (acquisition and pose estimation), planning, the planned motion
  // and the whole cycle (with the gripper and place overhead of an executed pick).
  double scan_s = 0, plan_s = 0, motion_s = 0, cycle_s = 0;
  std::string notes;
  std::string run;  // as AttemptRecord::run
};

// Whether a pick had a part to pick: a pick of an empty bin (status no_object) is a
// cycle, but neither a success nor a failure of picking.
inline bool had_a_part(const PickRecord& p) { return p.status != "no_object"; }

// A new globally unique record id: 128 random bits from the operating system, written
// as a UUID (version 4), "3f2b...-4...-a...". Not derived from any seed: two cells, or
// two runs of the same seeded experiment, never share one.
std::string new_record_uid();
// A record id derived from `key` (a 122-bit hash written as a UUID of version 8,
// RFC 9562): the same key gives the same id. For records that a deterministic process
// makes again when it is re-run (an experiment's shard requeued after a node failure),
// so that the store keeps each of them once. Keys must be unique across the store.
std::string derived_record_uid(std::string_view key);

// The current time as ISO 8601 UTC with milliseconds, "2026-03-01T12:00:00.123Z".
std::string utc_now_iso8601();

// Text form of Omega(p) used by the log and the CSV files: "g001:1;g007:2". Characters
// that would be ambiguous in an id (';', ':', '%') are written as %3B, %3A, %25.
std::string format_candidates(const std::vector<CandidateGrasp>& candidates);
// Inverse of format_candidates; nullopt when the text is malformed.
std::optional<std::vector<CandidateGrasp>> parse_candidates(std::string_view text);

}  // namespace binpick
