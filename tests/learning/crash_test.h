// The durability test of both back ends: the crash writer (crash_writer.cpp) appends to
// a log and is killed with SIGKILL at random (seeded) instants, `rounds` times: odd
// rounds after it has promised something (while it is committing), even rounds 0-20 ms
// after its start (often while the log is opened or created). After every kill the log
// must open, pass its integrity check, and hold every attempt whose record() had
// returned, field for field. Needs BINPICK_CRASH_WRITER (the writer's path).
#pragma once

#include <gtest/gtest.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdio>
#include <map>
#include <random>
#include <sstream>
#include <string>

#include "binpick/learning/experience_log.h"
#include "learning/crash_record.h"

namespace binpick::test {

inline void expect_same(const AttemptRecord& a, const AttemptRecord& b) {
  EXPECT_EQ(a.cell, b.cell);
  EXPECT_EQ(a.object, b.object);
  EXPECT_TRUE(a.base_from_object.isApprox(b.base_from_object, 1e-12));
  EXPECT_EQ(a.pose_score, b.pose_score);
  ASSERT_EQ(a.candidates.size(), b.candidates.size());
  for (size_t i = 0; i < a.candidates.size(); ++i) {
    EXPECT_EQ(a.candidates[i].grasp_id, b.candidates[i].grasp_id);
    EXPECT_EQ(a.candidates[i].priority, b.candidates[i].priority);
  }
  EXPECT_EQ(a.grasp_id, b.grasp_id);
  EXPECT_EQ(a.policy, b.policy);
  EXPECT_EQ(a.priority_set, b.priority_set);
  EXPECT_EQ(a.planning_status, b.planning_status);
  EXPECT_EQ(a.planning_time_ms, b.planning_time_ms);
  EXPECT_EQ(a.success, b.success);
  EXPECT_EQ(a.failure_reason, b.failure_reason);
  EXPECT_EQ(a.motion_time_s, b.motion_time_s);
  EXPECT_EQ(a.notes, b.notes);
}

// Runs the rounds against `location` (a file or a server URL); *promised_count is the
// number of attempts the writer promised in all.
inline void kill_writer_rounds(const std::string& location, int rounds, std::uint64_t seed,
                               std::size_t* promised_count) {
  std::mt19937_64 rng(seed);
  std::map<std::int64_t, std::pair<int, int>> promised;  // id -> (round, seq)
  for (int round = 0; round < rounds; ++round) {
    int fds[2];
    ASSERT_EQ(::pipe(fds), 0);
    const pid_t pid = ::fork();
    ASSERT_GE(pid, 0);
    if (pid == 0) {
      ::dup2(fds[1], 1);
      ::close(fds[0]);
      ::close(fds[1]);
      const std::string r = std::to_string(round);
      ::execl(BINPICK_CRASH_WRITER, BINPICK_CRASH_WRITER, location.c_str(), r.c_str(), static_cast<char*>(nullptr));
      ::_exit(127);
    }
    ::close(fds[1]);
    std::string out;
    char buf[4096];
    ssize_t n;
    if (round % 2 == 1) {
      // Odd rounds: let the writer promise something first, then kill it 0-30 ms later,
      // while it is committing.
      while (out.find('\n') == std::string::npos && (n = ::read(fds[0], buf, sizeof buf)) > 0) {
        out.append(buf, static_cast<size_t>(n));
      }
      ::usleep(static_cast<useconds_t>(rng() % 30000));
    } else {
      // Even rounds: 0-20 ms after the start, often while the log is opened or created.
      ::usleep(static_cast<useconds_t>(rng() % 20000));
    }
    ::kill(pid, SIGKILL);
    int status = 0;
    ASSERT_EQ(::waitpid(pid, &status, 0), pid);
    ASSERT_TRUE(WIFSIGNALED(status) && WTERMSIG(status) == SIGKILL)
        << "the writer ended by itself (status " << status << ") in round " << round;
    while ((n = ::read(fds[0], buf, sizeof buf)) > 0) out.append(buf, static_cast<size_t>(n));
    ::close(fds[0]);
    std::istringstream lines(out);
    std::string line;
    int this_round = 0;
    while (std::getline(lines, line)) {
      if (lines.eof()) break;  // a line cut short by the kill (never promised in full)
      long long id;
      int r, s;
      ASSERT_EQ(std::sscanf(line.c_str(), "%lld %d %d", &id, &r, &s), 3) << line;
      ASSERT_EQ(r, round);
      ASSERT_TRUE(promised.emplace(id, std::make_pair(r, s)).second) << "id " << id << " given twice";
      ++this_round;
    }
    if (round % 2 == 1) {
      EXPECT_GT(this_round, 0);
    }
    if (promised.empty()) continue;
    auto log = ExperienceLog::open(location, ExperienceLog::Mode::ReadOnly);
    ASSERT_EQ(log.integrity_check(), "ok") << "round " << round;
    EXPECT_GE(log.count(), static_cast<std::int64_t>(promised.size()));
    for (const auto& [id, rs] : promised) {
      const auto a = log.attempt(id);
      ASSERT_TRUE(a) << "attempt " << id << " (round " << rs.first << ", seq " << rs.second
                     << ") was promised but is gone after round " << round;
      expect_same(*a, crash_record(rs.first, rs.second));
    }
  }
  *promised_count = promised.size();
}

}  // namespace binpick::test
