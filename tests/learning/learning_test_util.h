// Shared utilities of the learning tests: temporary directories, small grasp databases,
// file snapshots (to prove that reading never changes a file).
#pragma once

#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <sstream>
#include <string>

#include "binpick/learning/attempt.h"
#include "binpick/objects/grasp_database.h"
#include "support/scratch_root.h"

namespace binpick::test {

class TempDir {
 public:
  TempDir() : path_(binpick::testing::unique_scratch_dir("learning_").string()) {}
  ~TempDir() {
    const std::string cmd = "rm -rf '" + path_ + "'";
    if (std::system(cmd.c_str()) != 0) std::fprintf(stderr, "could not remove %s\n", path_.c_str());
  }
  std::string file(const std::string& name) const { return path_ + "/" + name; }
  const std::string& path() const { return path_; }

 private:
  std::string path_;
};

inline std::string read_bytes(const std::string& path);

#ifdef BINPICK_EXE
// The real binpick executable with `args` (shell words), its exit code and output.
struct CliResult {
  int code = -1;
  std::string out, err;
};
inline CliResult run_binpick(const TempDir& dir, const std::string& args) {
  const std::string out = dir.file("stdout.txt"), err = dir.file("stderr.txt");
  const std::string cmd = std::string("'") + BINPICK_EXE + "' " + args + " > '" + out + "' 2> '" + err + "'";
  const int status = std::system(cmd.c_str());
  CliResult r;
  r.code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  r.out = read_bytes(out);
  r.err = read_bytes(err);
  return r;
}
#endif

inline std::string read_bytes(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

inline void write_bytes(const std::string& path, const std::string& bytes) {
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  out << bytes;
}

// Content and modification time of a file.
struct FileSnapshot {
  std::string bytes;
  long long mtime_ns = 0;
  bool operator==(const FileSnapshot& o) const { return bytes == o.bytes && mtime_ns == o.mtime_ns; }
};

inline FileSnapshot snapshot(const std::string& path) {
  FileSnapshot s;
  s.bytes = read_bytes(path);
  struct stat st {};
  if (::stat(path.c_str(), &st) == 0) s.mtime_ns = st.st_mtim.tv_sec * 1000000000LL + st.st_mtim.tv_nsec;
  return s;
}

// n grasps "g000".."g(n-1)" with priorities cycling through `levels` levels.
inline GraspDatabase make_grasp_db(int n, int levels = 3, const std::string& object = "t_part") {
  GraspDatabase db;
  db.object = object;
  db.priority_set = "baseline";
  db.priority_levels = levels;
  for (int i = 0; i < n; ++i) {
    Grasp g;
    char id[16];
    std::snprintf(id, sizeof id, "g%03d", i);
    g.id = id;
    g.tool = "narrow";
    g.object_from_tcp = Pose::Identity();
    g.object_from_tcp.translation() = Eigen::Vector3d(0.001 * i, 0, 0.01);
    g.priority = 1 + i % levels;
    db.grasps.push_back(g);
  }
  return db;
}

inline AttemptRecord make_attempt(const std::string& grasp, bool success, const std::string& set = "baseline") {
  AttemptRecord a;
  a.cell = "cell1";
  a.object = "t_part";
  a.grasp_id = grasp;
  a.success = success;
  a.failure_reason = success ? FailureReason::None : FailureReason::ObjectSlipped;
  a.policy = "highest_priority";
  a.priority_set = set;
  a.planning_status = "solved";
  a.planning_time_ms = 12.5;
  a.motion_time_s = 2.25;
  a.candidates = {{grasp, 1}, {"g001", 2}};
  a.base_from_object = Pose::Identity();
  a.base_from_object.translation() = Eigen::Vector3d(0.4, -0.1, 0.2);
  a.pose_score = 0.93;
  return a;
}

}  // namespace binpick::test
