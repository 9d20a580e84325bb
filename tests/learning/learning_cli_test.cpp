// End-to-end tests of the learning commands through the real binpick executable: exit
// codes, output formats, and that logs are never changed by reading them.
#include <gtest/gtest.h>
#include <unistd.h>
#include <sys/wait.h>

#include <nlohmann/json.hpp>

#include "binpick/learning/experience_log.h"
#include "learning/learning_test_util.h"

namespace binpick {
namespace {

using nlohmann::json;

using Result = test::CliResult;
Result run(const test::TempDir& dir, const std::string& args) { return test::run_binpick(dir, args); }

struct Cell {
  test::TempDir dir;
  std::string grasps = dir.file("t_part.grasps.yaml");
  std::string log = dir.file("cell1.bplog");
  Cell() {
    save_grasp_database(test::make_grasp_db(4, 3), grasps);
    auto l = ExperienceLog::open(log, ExperienceLog::Mode::Create);
    std::vector<AttemptRecord> batch;
    for (int i = 0; i < 30; ++i) batch.push_back(test::make_attempt("g000", i % 2 == 0));
    for (int i = 0; i < 30; ++i) batch.push_back(test::make_attempt("g001", i % 5 != 0));
    for (int i = 0; i < 50; ++i) batch.push_back(test::make_attempt("g001", i % 6 != 0, "updated-1"));
    l.record_batch(batch);
  }
};

TEST(LearningCli, CompareCountsReproducesTableII) {
  test::TempDir dir;
  Result r = run(dir, "compare --counts 1137:896 1119:937");
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.out.find("[0.764; 0.812]"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("[0.816; 0.859]"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("z = -3.00056"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("p = 0.00135"), std::string::npos) << r.out;
  r = run(dir, "compare --counts 1137:896 1119:937 --json");
  ASSERT_EQ(r.code, 0) << r.err;
  const json j = json::parse(r.out);
  for (const char* key : {"a", "b", "z", "p_value"}) EXPECT_TRUE(j.contains(key)) << key;
  for (const char* key : {"trials", "successes", "p_hat", "ci95"}) EXPECT_TRUE(j["a"].contains(key)) << key;
  EXPECT_NEAR(j["z"].get<double>(), -3.00056, 5e-6);
}

TEST(LearningCli, BadInputExitsWithTwo) {
  test::TempDir dir;
  Result r = run(dir, "compare --counts 0:0 10:5");
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("zero trials"), std::string::npos) << r.err;
  r = run(dir, "compare --counts 10:11 10:5");
  EXPECT_EQ(r.code, 2);
  const std::string foreign = dir.file("notes.txt");
  test::write_bytes(foreign, "not a log\n");
  const auto before = test::snapshot(foreign);
  r = run(dir, "compare --log '" + foreign + "'");
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("not an SQLite database"), std::string::npos) << r.err;
  r = run(dir, "log import '" + dir.file("missing.csv") + "' --log '" + foreign + "'");
  EXPECT_EQ(r.code, 2);
  EXPECT_EQ(test::snapshot(foreign), before);
  r = run(dir, "learn --log x --grasps y");  // --n-crit missing
  EXPECT_EQ(r.code, 2);
}

TEST(LearningCli, LearnCompareExportLeaveTheLogUntouched) {
  Cell c;
  const auto before = test::snapshot(c.log);
  const std::string updated = c.dir.file("updated.yaml");
  Result r = run(c.dir, "learn --log '" + c.log + "' --grasps '" + c.grasps + "' --n-crit 20 --priority-set baseline --out '" +
                            updated + "' --json");
  ASSERT_EQ(r.code, 0) << r.err;
  const json j = json::parse(r.out);
  EXPECT_EQ(j["attempts"], 60);
  EXPECT_DOUBLE_EQ(j["p_mean"].get<double>(), 39.0 / 60.0);
  for (const char* key : {"id", "n", "successes", "p_hat", "p_star", "priority_old", "priority_new"}) {
    EXPECT_TRUE(j["grasps"][0].contains(key)) << key;
  }
  EXPECT_EQ(j["grasps"][1]["priority_new"], 1);  // g001: 24/30
  const GraspDatabase u = load_grasp_database(updated);
  EXPECT_EQ(u.priority_set, "updated-1");
  EXPECT_EQ(u.priority_levels, 4);

  r = run(c.dir, "learn --log '" + c.log + "' --grasps '" + c.grasps + "' --n-crit 20 --levels 3");
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.out.find("3 priority levels"), std::string::npos) << r.out;

  r = run(c.dir, "compare --log '" + c.log + "' --json");
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_EQ(json::parse(r.out)["b"]["label"], "updated-1");

  const std::string csv = c.dir.file("export.csv");
  r = run(c.dir, "log export --log '" + c.log + "' --out '" + csv + "'");
  ASSERT_EQ(r.code, 0) << r.err;
  r = run(c.dir, "log info --log '" + c.log + "'");
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.out.find("110 attempts"), std::string::npos) << r.out;
  EXPECT_EQ(test::snapshot(c.log), before);

  // The exported CSV learns the same as the log.
  r = run(c.dir, "learn --log '" + csv + "' --grasps '" + c.grasps + "' --n-crit 20 --priority-set baseline --json");
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_EQ(json::parse(r.out)["grasps"], j["grasps"]);

  // Import into a new log, then refuse to export over it.
  const std::string copy = c.dir.file("copy.bplog");
  r = run(c.dir, "log import '" + csv + "' --log '" + copy + "' --grasps '" + c.grasps + "'");
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.out.find("imported 110 attempts"), std::string::npos) << r.out;
  r = run(c.dir, "log export --log '" + copy + "' --out '" + copy + "'");
  EXPECT_EQ(r.code, 2);
}

TEST(LearningCli, UnknownGraspInLogIsBadInput) {
  Cell c;
  { ExperienceLog::open(c.log, ExperienceLog::Mode::OpenExisting).record(test::make_attempt("g404", true)); }
  const Result r = run(c.dir, "learn --log '" + c.log + "' --grasps '" + c.grasps + "' --n-crit 5");
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("unknown grasp_id 'g404'"), std::string::npos) << r.err;
}

TEST(LearningCli, SampleSize) {
  test::TempDir dir;
  const Result r = run(dir, "sample-size --p-a 0.5 --p-b 0.6 --json");
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_EQ(json::parse(r.out)["attempts_per_set"], 305);
}

}  // namespace
}  // namespace binpick

namespace binpick {
namespace {

// `log export > full disk` used to exit 0 with the CSV lost.
TEST(LearningCli, ExportToAFullDiskFails) {
  if (::access("/dev/full", W_OK) != 0) GTEST_SKIP() << "no /dev/full on this machine";
  Cell c;
  const std::string cmd = std::string("'") + BINPICK_EXE + "' log export --log '" + c.log + "' > /dev/full 2> '" +
                          c.dir.file("err.txt") + "'";
  const int status = std::system(cmd.c_str());
  ASSERT_TRUE(WIFEXITED(status));
  EXPECT_EQ(WEXITSTATUS(status), 2);
  EXPECT_NE(test::read_bytes(c.dir.file("err.txt")).find("standard output: cannot write"), std::string::npos);
}

}  // namespace
}  // namespace binpick
