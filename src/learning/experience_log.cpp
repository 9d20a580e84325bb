// The experience log's one face over its two back ends: it checks the mode and the
// records, gives each record its uid and time, and leaves storing and reading to the
// back end (sqlite_log.cpp, postgres_log.cpp).
#include "binpick/learning/experience_log.h"

#include "binpick/core/error.h"
#include "learning/log_backend.h"

namespace binpick {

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
  const size_t colon = out.find(':', start);
  if (at != std::string::npos && at >= start && colon != std::string::npos && colon < at) {
    out.replace(colon + 1, at - colon - 1, "***");
  }
  // ...?password=secret&... as a query parameter.
  for (size_t p = out.find("password="); p != std::string::npos; p = out.find("password=", p + 1)) {
    if (p == 0 || (out[p - 1] != '?' && out[p - 1] != '&')) continue;
    const size_t value = p + 9;
    const size_t end = out.find('&', value);
    out.replace(value, (end == std::string::npos ? out.size() : end) - value, "***");
  }
  return out;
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
  return impl_->insert(nullptr, log_sql::ready(attempts, impl_->location, utc_now_iso8601()), nullptr);
}

std::int64_t ExperienceLog::record_pick(const PickRecord& pick, const std::vector<AttemptRecord>& attempts,
                                        std::vector<std::int64_t>* attempt_ids) {
  if (impl_->read_only) throw InputError(impl_->location, "", "opened read-only; cannot record picks");
  const std::string now = utc_now_iso8601();
  std::vector<AttemptRecord> rows = log_sql::ready(attempts, impl_->location, now);
  const PickRecord p = log_sql::ready(pick, rows.size(), impl_->location, now);
  std::int64_t pick_id = 0;
  std::vector<std::int64_t> ids = impl_->insert(&p, rows, &pick_id);
  if (attempt_ids) *attempt_ids = std::move(ids);
  return pick_id;
}

namespace {

// A run filter needs the run column of schema 5.
const AttemptFilter& checked(const AttemptFilter& filter, const ExperienceLog::Impl& impl) {
  if (filter.run && impl.schema_version < 5) {
    throw InputError(impl.location, "run",
                     "the store is of schema version " + std::to_string(impl.schema_version) +
                         ", which holds no runs (they came with version 5); migrate it with 'binpick log migrate'");
  }
  return filter;
}

}  // namespace

std::vector<PickRecord> ExperienceLog::picks(const AttemptFilter& filter) const {
  std::vector<PickRecord> out;
  impl_->for_each_pick(checked(filter, *impl_), [&](const PickRecord& p) { out.push_back(p); });
  return out;
}

void ExperienceLog::for_each_pick(const AttemptFilter& filter, const std::function<void(const PickRecord&)>& fn) const {
  impl_->for_each_pick(checked(filter, *impl_), fn);
}

PickTotals ExperienceLog::pick_totals(const AttemptFilter& filter) const {
  return impl_->pick_totals(checked(filter, *impl_));
}
std::int64_t ExperienceLog::count(const AttemptFilter& filter) const { return impl_->count(checked(filter, *impl_)); }

std::vector<AttemptRecord> ExperienceLog::attempts(const AttemptFilter& filter) const {
  std::vector<AttemptRecord> out;
  impl_->for_each_attempt(checked(filter, *impl_), [&](const AttemptRecord& a) { out.push_back(a); });
  return out;
}

std::optional<AttemptRecord> ExperienceLog::attempt(std::int64_t id) const { return impl_->attempt(id); }

void ExperienceLog::for_each_attempt(const AttemptFilter& filter,
                                     const std::function<void(const AttemptRecord&)>& fn) const {
  impl_->for_each_attempt(checked(filter, *impl_), fn);
}

void ExperienceLog::for_each_outcome(const AttemptFilter& filter,
                                     const std::function<void(const OutcomeRow&)>& fn) const {
  impl_->for_each_outcome(checked(filter, *impl_), fn);
}

std::vector<GraspOutcomeCount> ExperienceLog::outcome_counts(const AttemptFilter& filter) const {
  return impl_->outcome_counts(checked(filter, *impl_));
}

std::vector<std::string> ExperienceLog::priority_sets() const { return impl_->distinct("priority_set"); }
std::vector<std::string> ExperienceLog::objects() const { return impl_->distinct("object"); }
std::vector<std::string> ExperienceLog::cells() const { return impl_->distinct("cell"); }
std::string ExperienceLog::integrity_check() const { return impl_->integrity_check(); }

std::int64_t ExperienceLog::publish_priority_set(const PublishedPrioritySet& set) {
  if (impl_->read_only) throw InputError(impl_->location, "", "opened read-only; cannot publish a priority set");
  if (impl_->schema_version < 4) {
    throw InputError(impl_->location, "meta.schema_version", "a log of schema version " +
                                                                 std::to_string(impl_->schema_version) +
                                                                 " holds no priority sets; migrate it first");
  }
  if (set.object.empty() || set.name.empty() || set.grasps.empty()) {
    throw InputError(impl_->location, "priority set", "a published set needs its object, its name and its grasps");
  }
  PublishedPrioritySet s = set;
  if (s.published.empty()) s.published = utc_now_iso8601();
  return impl_->publish(s);
}

std::optional<PublishedPrioritySet> ExperienceLog::priority_set_in_force(const std::string& cell,
                                                                        const std::string& object) const {
  if (impl_->schema_version < 4) return std::nullopt;
  auto sets = impl_->published(cell, object, 1);
  if (sets.empty()) return std::nullopt;
  return std::move(sets.front());
}

std::vector<PublishedPrioritySet> ExperienceLog::published_priority_sets() const {
  if (impl_->schema_version < 4) return {};
  return impl_->published("", "", 0);
}

}  // namespace binpick
