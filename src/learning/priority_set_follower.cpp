#include "binpick/learning/priority_set_follower.h"

#include "binpick/core/error.h"

namespace binpick {

PrioritySetFollower::PrioritySetFollower(std::string store, std::string cell, LogOpenOptions options)
    : store_(std::move(store)), cell_(std::move(cell)), options_(options) {}

std::optional<GraspDatabase> PrioritySetFollower::newer(const std::string& object) {
  try {
    if (!log_) log_.emplace(ExperienceLog::open(store_, ExperienceLog::Mode::ReadOnly, options_));
    const auto set = log_->priority_set_in_force(cell_, object);
    error_.clear();
    if (!set || set->id == in_force(object)) return std::nullopt;
    GraspDatabase db = parse_grasp_database(set->grasps, printable_location(store_) + ": priority set " +
                                                             std::to_string(set->id));
    if (db.object != object) {
      error_ = printable_location(store_) + ": priority set " + std::to_string(set->id) + " is for '" + db.object +
               "', published as one for '" + object + "'";
      return std::nullopt;
    }
    returned_[object] = set->id;
    return db;
  } catch (const LogUnavailable& e) {
    log_.reset();  // reconnect at the next call
    error_ = e.what();
  } catch (const InputError& e) {
    log_.reset();
    error_ = e.what();
  }
  return std::nullopt;
}

std::int64_t PrioritySetFollower::in_force(const std::string& object) const {
  const auto it = returned_.find(object);
  return it == returned_.end() ? 0 : it->second;
}

}  // namespace binpick
