// The experience log's one face over its two back ends: it checks the mode and the
// records, gives each record its uid and time, and leaves storing and reading to the
// back end (sqlite_log.cpp, postgres_log.cpp).
#include "binpick/learning/experience_log.h"

#include <cmath>

#include "binpick/core/error.h"
#include "learning/log_backend.h"

namespace binpick {
namespace {

void validate(const AttemptRecord& a, const std::string& location) {
  const std::string where = "attempt for grasp '" + a.grasp_id + "'";
  if (a.grasp_id.empty()) throw InputError(location, "attempt", "grasp_id must not be empty");
  if (!std::isfinite(a.pose_score) || !std::isfinite(a.planning_time_ms) || !std::isfinite(a.motion_time_s)) {
    throw InputError(location, where, "pose_score, planning_time_ms and motion_time_s must be finite");
  }
  if (!a.base_from_object.matrix().allFinite()) throw InputError(location, where, "base_from_object must be finite");
  if (a.success && a.failure_reason != FailureReason::None) {
    throw InputError(location, where, "a successful attempt cannot have a failure reason");
  }
}

void validate(const PickRecord& p, const std::string& location) {
  const std::string where = "pick of scan '" + p.scan + "'";
  if (p.status.empty()) throw InputError(location, where, "status must not be empty");
  for (double t : {p.scan_s, p.plan_s, p.motion_s, p.cycle_s}) {
    if (!std::isfinite(t) || t < 0) {
      throw InputError(location, where, "scan_s, plan_s, motion_s and cycle_s must be finite and >= 0");
    }
  }
  if (p.estimates < 0 || p.candidates_tried < 0) throw InputError(location, where, "counts must be >= 0");
  if (p.success && !p.executed) throw InputError(location, where, "a successful pick must have been executed");
  if (p.success && p.reason != FailureReason::None) {
    throw InputError(location, where, "a successful pick cannot have a failure reason");
  }
}

// The records as stored: validated, with their uid and time.
std::vector<AttemptRecord> ready(const std::vector<AttemptRecord>& attempts, const std::string& location,
                                 const std::string& now) {
  std::vector<AttemptRecord> out = attempts;
  for (AttemptRecord& a : out) {
    validate(a, location);
    if (a.uid.empty()) a.uid = new_record_uid();
    if (a.time.empty()) a.time = now;
  }
  return out;
}

}  // namespace

bool is_server_location(std::string_view location) {
  return location.rfind("postgresql://", 0) == 0 || location.rfind("postgres://", 0) == 0;
}

std::string printable_location(std::string_view location) {
  std::string out(location);
  if (!is_server_location(location)) return out;
  // scheme://user:password@host...: the password is between the first ':' after the
  // scheme and the last '@' before the path.
  const size_t start = out.find("://") + 3;
  const size_t path = out.find('/', start);
  const size_t at = out.rfind('@', path == std::string::npos ? std::string::npos : path);
  if (at == std::string::npos || at < start) return out;
  const size_t colon = out.find(':', start);
  if (colon == std::string::npos || colon > at) return out;
  return out.replace(colon + 1, at - colon - 1, "***");
}

ExperienceLog::ExperienceLog(std::unique_ptr<Impl> impl) : impl_(std::move(impl)) {}
ExperienceLog::ExperienceLog(ExperienceLog&&) noexcept = default;
ExperienceLog& ExperienceLog::operator=(ExperienceLog&&) noexcept = default;
ExperienceLog::~ExperienceLog() = default;

ExperienceLog ExperienceLog::open(const std::string& location, Mode mode, const LogOpenOptions& options) {
  if (is_server_location(location)) return ExperienceLog(open_postgres_log(location, mode, options));
  return ExperienceLog(open_sqlite_log(location, mode));
}

const std::string& ExperienceLog::path() const { return impl_->location; }
const char* ExperienceLog::backend() const { return impl_->backend(); }
bool ExperienceLog::read_only() const { return impl_->read_only; }
int ExperienceLog::schema_version() const { return impl_->schema_version; }

std::int64_t ExperienceLog::record(const AttemptRecord& attempt) { return record_batch({attempt}).front(); }

std::vector<std::int64_t> ExperienceLog::record_batch(const std::vector<AttemptRecord>& attempts) {
  if (impl_->read_only) throw InputError(impl_->location, "", "opened read-only; cannot record attempts");
  if (attempts.empty()) return {};
  return impl_->insert(nullptr, ready(attempts, impl_->location, utc_now_iso8601()), nullptr);
}

std::int64_t ExperienceLog::record_pick(const PickRecord& pick, const std::vector<AttemptRecord>& attempts,
                                        std::vector<std::int64_t>* attempt_ids) {
  if (impl_->read_only) throw InputError(impl_->location, "", "opened read-only; cannot record picks");
  validate(pick, impl_->location);
  const std::string now = utc_now_iso8601();
  std::vector<AttemptRecord> rows = ready(attempts, impl_->location, now);
  PickRecord p = pick;
  if (p.uid.empty()) p.uid = new_record_uid();
  if (p.time.empty()) p.time = now;
  p.attempts = static_cast<int>(rows.size());
  std::int64_t pick_id = 0;
  std::vector<std::int64_t> ids = impl_->insert(&p, rows, &pick_id);
  if (attempt_ids) *attempt_ids = std::move(ids);
  return pick_id;
}

std::vector<PickRecord> ExperienceLog::picks(const AttemptFilter& filter) const {
  std::vector<PickRecord> out;
  impl_->for_each_pick(filter, [&](const PickRecord& p) { out.push_back(p); });
  return out;
}

PickTotals ExperienceLog::pick_totals(const AttemptFilter& filter) const { return impl_->pick_totals(filter); }
std::int64_t ExperienceLog::count(const AttemptFilter& filter) const { return impl_->count(filter); }

std::vector<AttemptRecord> ExperienceLog::attempts(const AttemptFilter& filter) const {
  std::vector<AttemptRecord> out;
  impl_->for_each_attempt(filter, [&](const AttemptRecord& a) { out.push_back(a); });
  return out;
}

std::optional<AttemptRecord> ExperienceLog::attempt(std::int64_t id) const { return impl_->attempt(id); }

void ExperienceLog::for_each_attempt(const AttemptFilter& filter,
                                     const std::function<void(const AttemptRecord&)>& fn) const {
  impl_->for_each_attempt(filter, fn);
}

void ExperienceLog::for_each_outcome(const AttemptFilter& filter,
                                     const std::function<void(const OutcomeRow&)>& fn) const {
  impl_->for_each_outcome(filter, fn);
}

std::vector<GraspOutcomeCount> ExperienceLog::outcome_counts(const AttemptFilter& filter) const {
  return impl_->outcome_counts(filter);
}

std::vector<std::string> ExperienceLog::priority_sets() const { return impl_->distinct("priority_set"); }
std::vector<std::string> ExperienceLog::objects() const { return impl_->distinct("object"); }
std::string ExperienceLog::integrity_check() const { return impl_->integrity_check(); }

}  // namespace binpick
