#include "binpick/learning/attempt.h"

#include <sys/random.h>

#include <cerrno>
#include <chrono>
#include <cstdio>
#include <ctime>
#include <stdexcept>

namespace binpick {
namespace {

struct ReasonName {
  FailureReason reason;
  const char* name;
};

// Keep in enumerator order: to_string indexes this table.
constexpr ReasonName kReasonNames[] = {
    {FailureReason::None, "none"},
    {FailureReason::NoFeasibleGrasp, "no_feasible_grasp"},
    {FailureReason::NoIk, "no_ik"},
    {FailureReason::NoPath, "no_path"},
    {FailureReason::PlanningTimeout, "planning_timeout"},
    {FailureReason::ApproachBlocked, "approach_blocked"},
    {FailureReason::RetreatBlocked, "retreat_blocked"},
    {FailureReason::RetreatBlockedByPart, "retreat_blocked_by_part"},
    {FailureReason::PlaceBlocked, "place_blocked"},
    {FailureReason::CollisionDuringExecution, "collision_during_execution"},
    {FailureReason::ObjectMissed, "object_missed"},
    {FailureReason::JawOnPart, "jaw_on_part"},
    {FailureReason::NoSeal, "no_seal"},
    {FailureReason::ObjectDropped, "object_dropped"},
    {FailureReason::ObjectSlipped, "object_slipped"},
    {FailureReason::Interference, "interference"},
    {FailureReason::PoseEstimateError, "pose_estimate_error"},
    {FailureReason::Other, "other"},
};

void append_escaped_id(std::string& out, const std::string& id) {
  for (char c : id) {
    if (c == ';') {
      out += "%3B";
    } else if (c == ':') {
      out += "%3A";
    } else if (c == '%') {
      out += "%25";
    } else {
      out += c;
    }
  }
}

std::optional<std::string> unescape_id(std::string_view text) {
  std::string out;
  for (size_t i = 0; i < text.size(); ++i) {
    if (text[i] != '%') {
      out += text[i];
      continue;
    }
    if (i + 2 >= text.size()) return std::nullopt;
    const std::string_view code = text.substr(i + 1, 2);
    if (code == "3B") {
      out += ';';
    } else if (code == "3A") {
      out += ':';
    } else if (code == "25") {
      out += '%';
    } else {
      return std::nullopt;
    }
    i += 2;
  }
  return out;
}

}  // namespace

const char* to_string(FailureReason reason) {
  const auto i = static_cast<size_t>(reason);
  return i < std::size(kReasonNames) ? kReasonNames[i].name : "other";
}

std::optional<FailureReason> failure_reason_from_string(std::string_view text) {
  for (const ReasonName& r : kReasonNames) {
    if (text == r.name) return r.reason;
  }
  return std::nullopt;
}

const std::vector<FailureReason>& all_failure_reasons() {
  static const std::vector<FailureReason> all = [] {
    std::vector<FailureReason> v;
    for (const ReasonName& r : kReasonNames) v.push_back(r.reason);
    return v;
  }();
  return all;
}

namespace {

// 16 bytes as a UUID with the given version nibble and the RFC 4122 variant.
std::string format_uuid(unsigned char b[16], unsigned version) {
  b[6] = static_cast<unsigned char>((b[6] & 0x0f) | (version << 4));
  b[8] = static_cast<unsigned char>((b[8] & 0x3f) | 0x80);
  char out[37];
  std::snprintf(out, sizeof out, "%02x%02x%02x%02x-%02x%02x-%02x%02x-%02x%02x-%02x%02x%02x%02x%02x%02x", b[0], b[1],
                b[2], b[3], b[4], b[5], b[6], b[7], b[8], b[9], b[10], b[11], b[12], b[13], b[14], b[15]);
  return out;
}

}  // namespace

std::string new_record_uid() {
  unsigned char b[16];
  size_t got = 0;
  while (got < sizeof b) {
    const ssize_t n = ::getrandom(b + got, sizeof b - got, 0);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) throw std::runtime_error("getrandom failed: no random bytes for a record id");
    got += static_cast<size_t>(n);
  }
  return format_uuid(b, 4);
}

std::string derived_record_uid(std::string_view key) {
  // Two 64-bit FNV-1a hashes of the key (different offset bases), each through the
  // SplitMix64 finaliser so that every key bit reaches every output bit.
  auto hash = [&](std::uint64_t h) {
    for (unsigned char c : key) h = (h ^ c) * 0x100000001b3ULL;
    h ^= h >> 30;
    h *= 0xbf58476d1ce4e5b9ULL;
    h ^= h >> 27;
    h *= 0x94d049bb133111ebULL;
    return h ^ (h >> 31);
  };
  const std::uint64_t hi = hash(0xcbf29ce484222325ULL), lo = hash(0x84222325cbf29ce4ULL ^ key.size());
  unsigned char b[16];
  for (int i = 0; i < 8; ++i) {
    b[i] = static_cast<unsigned char>(hi >> (56 - 8 * i));
    b[8 + i] = static_cast<unsigned char>(lo >> (56 - 8 * i));
  }
  return format_uuid(b, 8);
}

std::string utc_now_iso8601() {
  using namespace std::chrono;
  const auto now = system_clock::now();
  const std::time_t t = system_clock::to_time_t(now);
  const long long ms = duration_cast<milliseconds>(now.time_since_epoch()).count() % 1000;
  std::tm tm{};
  gmtime_r(&t, &tm);
  char buf[96];
  std::snprintf(buf, sizeof buf, "%04d-%02d-%02dT%02d:%02d:%02d.%03lldZ", tm.tm_year + 1900, tm.tm_mon + 1,
                tm.tm_mday, tm.tm_hour, tm.tm_min, tm.tm_sec, ms);
  return buf;
}

std::string format_candidates(const std::vector<CandidateGrasp>& candidates) {
  std::string out;
  for (size_t i = 0; i < candidates.size(); ++i) {
    if (i > 0) out += ';';
    append_escaped_id(out, candidates[i].grasp_id);
    out += ':';
    out += std::to_string(candidates[i].priority);
  }
  return out;
}

std::optional<std::vector<CandidateGrasp>> parse_candidates(std::string_view text) {
  std::vector<CandidateGrasp> out;
  if (text.empty()) return out;
  size_t start = 0;
  while (start <= text.size()) {
    size_t end = text.find(';', start);
    if (end == std::string_view::npos) end = text.size();
    const std::string_view item = text.substr(start, end - start);
    const size_t colon = item.rfind(':');
    if (colon == std::string_view::npos || colon == 0 || colon + 1 == item.size()) return std::nullopt;
    auto id = unescape_id(item.substr(0, colon));
    if (!id) return std::nullopt;
    const std::string digits(item.substr(colon + 1));
    size_t used = 0;
    int priority = 0;
    try {
      priority = std::stoi(digits, &used);
    } catch (const std::exception&) {
      return std::nullopt;
    }
    if (used != digits.size()) return std::nullopt;
    out.push_back({*id, priority});
    start = end + 1;
    if (end == text.size()) break;
  }
  return out;
}

}  // namespace binpick
