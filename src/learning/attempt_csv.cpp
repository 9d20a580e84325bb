#include "binpick/learning/attempt_csv.h"

#include <cctype>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <map>
#include <ostream>
#include <sstream>
#include <unordered_set>

#include "binpick/core/error.h"
#include "core/input_file.h"

namespace binpick {
namespace {

enum Column {
  kId, kTime, kCell, kObject, kGraspId, kOutcome, kFailureReason, kPolicy, kPrioritySet, kPlanningStatus,
  kPlanningTimeMs, kMotionTimeS, kPoseScore, kBaseFromObject, kCandidates, kNotes, kRun, kColumnCount
};

const std::vector<std::string> kColumns = {
    "id", "time", "cell", "object", "grasp_id", "outcome", "failure_reason", "policy", "priority_set",
    "planning_status", "planning_time_ms", "motion_time_s", "pose_score", "base_from_object", "candidates", "notes", "run"};

// One CSV record: its fields and the line it starts on.
struct Row {
  std::vector<std::string> fields;
  int line = 0;
};

// Splits RFC 4180 text into records. Throws for an unterminated quote.
std::vector<Row> split_records(const std::string& text, const std::string& source) {
  std::vector<Row> rows;
  size_t i = 0;
  if (text.compare(0, 3, "\xEF\xBB\xBF") == 0) i = 3;
  int line = 1;
  while (i < text.size()) {
    Row row;
    row.line = line;
    std::string field;
    bool any = false;
    for (;;) {
      if (i < text.size() && text[i] == '"') {
        const int quote_line = line;
        ++i;
        for (;;) {
          if (i >= text.size()) throw InputError(source, "line " + std::to_string(quote_line), "unterminated quote");
          if (text[i] == '"') {
            if (i + 1 < text.size() && text[i + 1] == '"') {
              field += '"';
              i += 2;
              continue;
            }
            ++i;
            break;
          }
          if (text[i] == '\n') ++line;
          field += text[i++];
        }
        any = true;
      }
      // Unquoted part (or what follows a closing quote, taken literally).
      while (i < text.size() && text[i] != ',' && text[i] != '\n' && text[i] != '\r') {
        field += text[i++];
        any = true;
      }
      if (i < text.size() && text[i] == ',') {
        row.fields.push_back(std::move(field));
        field.clear();
        any = true;
        ++i;
        continue;
      }
      // End of record.
      row.fields.push_back(std::move(field));
      if (i < text.size() && text[i] == '\r') ++i;
      if (i < text.size() && text[i] == '\n') ++i;
      ++line;
      break;
    }
    if (any) rows.push_back(std::move(row));
  }
  return rows;
}

std::string trim(const std::string& s) {
  size_t b = 0, e = s.size();
  while (b < e && std::isspace(static_cast<unsigned char>(s[b]))) ++b;
  while (e > b && std::isspace(static_cast<unsigned char>(s[e - 1]))) --e;
  return s.substr(b, e - b);
}

std::string lower(std::string s) {
  for (char& c : s) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return s;
}

bool parse_number(const std::string& text, double* out) {
  const std::string t = trim(text);
  if (t.empty()) return false;
  char* end = nullptr;
  const double v = std::strtod(t.c_str(), &end);
  if (end != t.c_str() + t.size() || !std::isfinite(v)) return false;
  *out = v;
  return true;
}

// Collects row errors and throws one InputError naming the first line and listing the
// next ones.
class ErrorList {
 public:
  explicit ErrorList(std::string source) : source_(std::move(source)) {}
  void add(int line, const std::string& problem) {
    if (errors_.size() < 10) errors_.emplace_back(line, problem);
    ++total_;
  }
  void throw_if_any() const {
    if (errors_.empty()) return;
    std::string problem = errors_.front().second;
    if (total_ > 1) {
      problem += " (" + std::to_string(total_) + " malformed rows in all; also";
      for (size_t i = 1; i < errors_.size(); ++i) {
        problem += (i == 1 ? " " : "; ") + std::string("line ") + std::to_string(errors_[i].first) + ": " +
                   errors_[i].second;
      }
      if (total_ > errors_.size()) problem += "; ...";
      problem += ")";
    }
    throw InputError(source_, "line " + std::to_string(errors_.front().first), problem);
  }

 private:
  std::string source_;
  std::vector<std::pair<int, std::string>> errors_;
  size_t total_ = 0;
};

void write_field(std::ostream& out, const std::string& s) {
  const bool quote = s.find_first_of(",\"\r\n") != std::string::npos ||
                     (!s.empty() && (std::isspace(static_cast<unsigned char>(s.front())) ||
                                     std::isspace(static_cast<unsigned char>(s.back()))));
  if (!quote) {
    out << s;
    return;
  }
  out << '"';
  for (char c : s) {
    if (c == '"') out << '"';
    out << c;
  }
  out << '"';
}

std::string number(double v) {
  char buf[40];
  std::snprintf(buf, sizeof buf, "%.17g", v);
  return buf;
}

}  // namespace

const std::vector<std::string>& attempt_csv_columns() { return kColumns; }

CsvAttempts parse_attempts_csv(const std::string& text, const std::string& source) {
  const std::vector<Row> rows = split_records(text, source);
  if (rows.empty()) throw InputError(source, "line 1", "empty file: expected a header row with grasp_id,outcome");
  CsvAttempts out;
  // Header: map each column position to a known column (or -1).
  const Row& header = rows.front();
  std::vector<int> column_of(header.fields.size(), -1);
  std::map<std::string, int> seen;
  for (size_t i = 0; i < header.fields.size(); ++i) {
    const std::string name = trim(header.fields[i]);
    if (seen.count(name)) {
      throw InputError(source, "line " + std::to_string(header.line), "duplicate column '" + name + "'");
    }
    seen[name] = static_cast<int>(i);
    for (int c = 0; c < kColumnCount; ++c) {
      if (name == kColumns[static_cast<size_t>(c)]) column_of[i] = c;
    }
    if (column_of[i] < 0) {
      out.warnings.push_back(source + ": line " + std::to_string(header.line) + ": unknown column '" + name +
                             "' ignored");
    }
  }
  for (const char* required : {"grasp_id", "outcome"}) {
    if (!seen.count(required)) {
      throw InputError(source, "line " + std::to_string(header.line),
                       std::string("missing required column '") + required +
                           "' (the minimal header is grasp_id,outcome)");
    }
  }

  ErrorList errors(source);
  for (size_t r = 1; r < rows.size(); ++r) {
    const Row& row = rows[r];
    if (row.fields.size() != header.fields.size()) {
      errors.add(row.line, "expected " + std::to_string(header.fields.size()) + " fields as in the header, got " +
                               std::to_string(row.fields.size()));
      continue;
    }
    AttemptRecord a;
    std::string problem;
    bool have_reason = false;
    for (size_t i = 0; i < row.fields.size() && problem.empty(); ++i) {
      const std::string& raw = row.fields[i];
      const std::string v = trim(raw);
      auto num = [&](double* dst) {
        if (v.empty()) return;
        if (!parse_number(v, dst)) problem = kColumns[static_cast<size_t>(column_of[i])] + " must be a finite number, got '" + v + "'";
      };
      switch (column_of[i]) {
        case kId: break;  // the log assigns ids
        case kTime: a.time = v; break;
        case kCell: a.cell = v; break;
        case kObject: a.object = v; break;
        case kGraspId:
          a.grasp_id = v;
          if (v.empty()) problem = "grasp_id must not be empty";
          break;
        case kOutcome: {
          const std::string o = lower(v);
          if (o == "1" || o == "success") {
            a.success = true;
          } else if (o == "0" || o == "failure") {
            a.success = false;
          } else {
            problem = "outcome must be 1/0 or success/failure, got '" + v + "'";
          }
          break;
        }
        case kFailureReason:
          if (!v.empty()) {
            auto reason = failure_reason_from_string(lower(v));
            if (!reason) {
              problem = "unknown failure_reason '" + v + "'";
            } else {
              a.failure_reason = *reason;
              have_reason = true;
            }
          }
          break;
        case kPolicy: a.policy = v; break;
        case kPrioritySet: a.priority_set = v; break;
        case kPlanningStatus: a.planning_status = v; break;
        case kPlanningTimeMs: num(&a.planning_time_ms); break;
        case kMotionTimeS: num(&a.motion_time_s); break;
        case kPoseScore: num(&a.pose_score); break;
        case kBaseFromObject:
          if (!v.empty()) {
            try {
              a.base_from_object = parse_pose(v, "base_from_object");
            } catch (const InputError& e) {
              problem = e.what();
            }
          }
          break;
        case kCandidates: {
          auto c = parse_candidates(v);
          if (!c) {
            problem = "malformed candidates '" + v + "' (expected id:priority;id:priority...)";
          } else {
            a.candidates = std::move(*c);
          }
          break;
        }
        case kNotes: a.notes = raw; break;
        case kRun: a.run = v; break;
        default: break;
      }
    }
    if (problem.empty() && have_reason && a.success && a.failure_reason != FailureReason::None) {
      problem = std::string("a successful attempt cannot have failure_reason '") + to_string(a.failure_reason) + "'";
    }
    if (!problem.empty()) {
      errors.add(row.line, problem);
      continue;
    }
    out.attempts.push_back(std::move(a));
    out.lines.push_back(row.line);
  }
  errors.throw_if_any();
  return out;
}

CsvAttempts read_attempts_csv(const std::string& path) {
  return parse_attempts_csv(read_input_file(path), path);
}

void check_csv_grasp_ids(const CsvAttempts& csv, const GraspDatabase& db, const std::string& source) {
  std::unordered_set<std::string> ids;
  for (const Grasp& g : db.grasps) ids.insert(g.id);
  ErrorList errors(source);
  for (size_t i = 0; i < csv.attempts.size(); ++i) {
    if (!ids.count(csv.attempts[i].grasp_id)) {
      errors.add(csv.lines[i], "unknown grasp_id '" + csv.attempts[i].grasp_id + "' (not in the grasp database for '" +
                                   db.object + "')");
    }
  }
  errors.throw_if_any();
}

void write_attempts_csv_header(std::ostream& out) {
  for (size_t i = 0; i < kColumns.size(); ++i) out << (i ? "," : "") << kColumns[i];
  out << "\n";
}

void write_attempt_csv_row(std::ostream& out, const AttemptRecord& a) {
  out << a.id << ',';
  write_field(out, a.time);
  out << ',';
  write_field(out, a.cell);
  out << ',';
  write_field(out, a.object);
  out << ',';
  write_field(out, a.grasp_id);
  out << ',' << (a.success ? "success" : "failure") << ',' << to_string(a.failure_reason) << ',';
  write_field(out, a.policy);
  out << ',';
  write_field(out, a.priority_set);
  out << ',';
  write_field(out, a.planning_status);
  out << ',' << number(a.planning_time_ms) << ',' << number(a.motion_time_s) << ',' << number(a.pose_score) << ',';
  write_field(out, format_pose(a.base_from_object));
  out << ',';
  write_field(out, format_candidates(a.candidates));
  out << ',';
  write_field(out, a.notes);
  out << ',';
  write_field(out, a.run);
  out << "\n";
}

}  // namespace binpick
