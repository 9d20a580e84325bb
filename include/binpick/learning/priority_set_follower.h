// What a cell of a fleet runs: the priority set in force for it in the store
// (ExperienceLog::priority_set_in_force), asked before each pick with one small query,
// so that a newly published set is used from the next pick on. When the store does not
// answer, the cell keeps the set it has and says why (error()).
//
// Usage (a pick loop):
//   PrioritySetFollower follow("postgresql://cell7@fleet-db/binpick", "cell7");
//   for (;;) {
//     if (auto db = follow.newer("t_part")) planner.set_grasp_database(*db);  // whole, from this pick on
//     PickPlan plan = planner.plan(scan, estimates);
//     ...
//   }
#pragma once

#include <cstdint>
#include <map>
#include <optional>
#include <string>

#include "binpick/learning/experience_log.h"
#include "binpick/objects/grasp_database.h"

namespace binpick {

class PrioritySetFollower {
 public:
  // Connects at the first call, not here.
  PrioritySetFollower(std::string store, std::string cell, LogOpenOptions options = {});

  // The grasp database in force for `object` when it is not the one this follower last
  // returned for it; nullopt when it is, when none is published, or when the store does
  // not answer (error() says why; the next call tries again). A published set that does
  // not parse is an error too, and is not returned.
  std::optional<GraspDatabase> newer(const std::string& object);

  // The id of the set last returned for `object` (0: none yet).
  std::int64_t in_force(const std::string& object) const;
  // Why the last call returned nothing new when it was not for lack of news; empty after
  // a call that reached the store.
  const std::string& error() const { return error_; }

 private:
  std::string store_, cell_;
  LogOpenOptions options_;
  std::optional<ExperienceLog> log_;
  std::map<std::string, std::int64_t> returned_;  // object -> id of the set returned
  std::string error_;
};

}  // namespace binpick
