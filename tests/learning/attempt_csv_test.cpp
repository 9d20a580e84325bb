#include "binpick/learning/attempt_csv.h"

#include <gtest/gtest.h>

#include <sstream>

#include "binpick/core/error.h"
#include "learning/learning_test_util.h"

namespace binpick {
namespace {

std::string error_of(const std::string& csv) {
  try {
    parse_attempts_csv(csv, "cell2.csv");
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

TEST(Csv, MinimalColumns) {
  const CsvAttempts c = parse_attempts_csv("grasp_id,outcome\ng001,1\ng002,0\ng001,success\ng003,FAILURE\n", "x.csv");
  ASSERT_EQ(c.attempts.size(), 4u);
  EXPECT_TRUE(c.attempts[0].success);
  EXPECT_FALSE(c.attempts[1].success);
  EXPECT_TRUE(c.attempts[2].success);
  EXPECT_FALSE(c.attempts[3].success);
  EXPECT_EQ(c.attempts[3].grasp_id, "g003");
  EXPECT_EQ(c.lines, (std::vector<int>{2, 3, 4, 5}));
  EXPECT_TRUE(c.warnings.empty());
}

TEST(Csv, OptionalColumnsAnyOrderBomCrlfBlankLines) {
  const CsvAttempts c = parse_attempts_csv(
      "\xEF\xBB\xBFoutcome,priority_set,grasp_id,failure_reason,shift\r\n0,updated-1,g7,jaw_on_part,night\r\n\r\n"
      "1,baseline,g8,,day\r\n",
      "x.csv");
  ASSERT_EQ(c.attempts.size(), 2u);
  EXPECT_EQ(c.attempts[0].priority_set, "updated-1");
  EXPECT_EQ(c.attempts[0].failure_reason, FailureReason::JawOnPart);
  EXPECT_EQ(c.attempts[1].grasp_id, "g8");
  EXPECT_EQ(c.lines, (std::vector<int>{2, 4}));
  ASSERT_EQ(c.warnings.size(), 1u);
  EXPECT_NE(c.warnings[0].find("'shift'"), std::string::npos);
}

TEST(Csv, ExportImportRoundTrip) {
  AttemptRecord a = test::make_attempt("g,odd \"id\"", false);
  a.id = 17;
  a.time = "2026-03-01T10:00:00.000Z";
  a.notes = "line one\nline two, with comma";
  a.failure_reason = FailureReason::NoSeal;
  a.candidates = {{"g,odd \"id\"", 1}, {"g:2", 3}};
  a.base_from_object = make_pose({0.1, 0.2, 0.3}, Eigen::Quaterniond(Eigen::AngleAxisd(0.7, Eigen::Vector3d(1, 2, 3).normalized())));
  a.planning_time_ms = 1.0 / 3.0;
  std::ostringstream out;
  write_attempts_csv_header(out);
  write_attempt_csv_row(out, a);
  write_attempt_csv_row(out, test::make_attempt("g002", true));
  const CsvAttempts c = parse_attempts_csv(out.str(), "rt.csv");
  ASSERT_EQ(c.attempts.size(), 2u);
  EXPECT_TRUE(c.warnings.empty());
  const AttemptRecord& b = c.attempts[0];
  EXPECT_EQ(b.id, 0);  // ids are the log's to assign
  EXPECT_EQ(b.time, a.time);
  EXPECT_EQ(b.grasp_id, a.grasp_id);
  EXPECT_EQ(b.notes, a.notes);
  EXPECT_EQ(b.failure_reason, FailureReason::NoSeal);
  EXPECT_EQ(b.planning_time_ms, a.planning_time_ms);
  EXPECT_EQ(b.motion_time_s, a.motion_time_s);
  EXPECT_EQ(b.pose_score, a.pose_score);
  EXPECT_TRUE(b.base_from_object.isApprox(a.base_from_object, 1e-15));
  ASSERT_EQ(b.candidates.size(), 2u);
  EXPECT_EQ(b.candidates[1].grasp_id, "g:2");
  EXPECT_EQ(b.candidates[1].priority, 3);
  EXPECT_EQ(c.lines[1], 4);  // the quoted note spans lines 2 and 3
  EXPECT_EQ(attempt_csv_columns().size(), 17u);
}

TEST(Csv, MalformedRowsNameTheirLines) {
  const std::string e = error_of("grasp_id,outcome,planning_time_ms\ng1,1,3\ng2,maybe,3\ng3,1\ng4,0,fast\n");
  EXPECT_NE(e.find("cell2.csv: line 3: outcome must be 1/0 or success/failure, got 'maybe'"), std::string::npos) << e;
  EXPECT_NE(e.find("3 malformed rows"), std::string::npos) << e;
  EXPECT_NE(e.find("line 4: expected 3 fields"), std::string::npos) << e;
  EXPECT_NE(e.find("line 5: planning_time_ms must be a finite number"), std::string::npos) << e;
}

TEST(Csv, OtherBadInput) {
  EXPECT_NE(error_of("").find("empty file"), std::string::npos);
  EXPECT_NE(error_of("grasp_id,result\ng1,1\n").find("missing required column 'outcome'"), std::string::npos);
  EXPECT_NE(error_of("grasp_id,outcome,outcome\n").find("duplicate column"), std::string::npos);
  EXPECT_NE(error_of("grasp_id,outcome\n\"g1,1\n").find("line 2: unterminated quote"), std::string::npos);
  EXPECT_NE(error_of("grasp_id,outcome\n,1\n").find("line 2: grasp_id must not be empty"), std::string::npos);
  EXPECT_NE(error_of("grasp_id,outcome,failure_reason\ng1,0,gremlins\n").find("unknown failure_reason"),
            std::string::npos);
  EXPECT_NE(error_of("grasp_id,outcome,failure_reason\ng1,1,no_seal\n").find("successful attempt"), std::string::npos);
  EXPECT_NE(error_of("grasp_id,outcome,base_from_object\ng1,1,1 2 3\n").find("line 2"), std::string::npos);
  EXPECT_NE(error_of("grasp_id,outcome,candidates\ng1,1,g1;g2\n").find("malformed candidates"), std::string::npos);
  EXPECT_NE(error_of("grasp_id,outcome,motion_time_s\ng1,1,nan\n").find("finite"), std::string::npos);
  EXPECT_THROW(read_attempts_csv("/nonexistent/x.csv"), InputError);
}

TEST(Csv, UnknownGraspIdsAgainstADatabase) {
  const GraspDatabase db = test::make_grasp_db(3);
  const CsvAttempts c = parse_attempts_csv("grasp_id,outcome\ng000,1\ng999,0\ng002,1\nzz,1\n", "x.csv");
  try {
    check_csv_grasp_ids(c, db, "x.csv");
    FAIL();
  } catch (const InputError& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find("x.csv: line 3: unknown grasp_id 'g999'"), std::string::npos) << m;
    EXPECT_NE(m.find("line 5: unknown grasp_id 'zz'"), std::string::npos) << m;
  }
  const CsvAttempts ok = parse_attempts_csv("grasp_id,outcome\ng000,1\n", "y.csv");
  EXPECT_NO_THROW(check_csv_grasp_ids(ok, db, "y.csv"));
}

}  // namespace
}  // namespace binpick
