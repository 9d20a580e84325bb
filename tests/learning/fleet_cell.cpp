// A simulated cell of the fleet test: writes COUNT attempts through an OutboxWriter, in
// picks of BATCH attempts (every other one as a pick record, the rest as batches), and
// prints the number of attempts promised so far after each call returns. The uids are
// "c<CELL>-r<RUN>-s<SEQ>", so the test can tell every attempt the cell made. At the end
// it flushes the outbox and prints "flushed".
//
// Usage: learning_fleet_cell STORE_URL OUTBOX CELL RUN COUNT BATCH
#include <unistd.h>

#include <cstdio>
#include <cstdlib>
#include <string>

#include "binpick/learning/outbox_writer.h"

int main(int argc, char** argv) {
  if (argc != 7) {
    std::fprintf(stderr, "usage: learning_fleet_cell STORE_URL OUTBOX CELL RUN COUNT BATCH\n");
    return 2;
  }
  const std::string cell = argv[3], run = argv[4];
  const int count = std::atoi(argv[5]), batch = std::atoi(argv[6]);
  auto say = [](const std::string& line) {
    const std::string text = line + "\n";
    if (::write(1, text.data(), text.size()) != static_cast<ssize_t>(text.size())) std::exit(3);
  };
  try {
    binpick::OutboxOptions options;
    options.outbox = argv[2];
    options.store.connect_timeout_s = 2;
    options.max_retry_s = 1;
    binpick::OutboxWriter writer(argv[1], options);
    for (int seq = 0, k = 0; seq < count; ++k) {
      std::vector<binpick::AttemptRecord> attempts;
      for (int i = 0; i < batch && seq < count; ++i, ++seq) {
        binpick::AttemptRecord a;
        a.uid = "c" + cell + "-r" + run + "-s" + std::to_string(seq);
        a.cell = "cell" + cell;
        a.object = "t_part";
        a.grasp_id = "g" + std::to_string(seq % 7);
        a.success = (seq * 13 + 5) % 10 < 6;
        a.failure_reason = a.success ? binpick::FailureReason::None : binpick::FailureReason::ObjectSlipped;
        a.priority_set = "baseline";
        attempts.push_back(a);
      }
      if (k % 2 == 1) {
        binpick::PickRecord p;
        p.uid = "c" + cell + "-r" + run + "-p" + std::to_string(k);
        p.cell = "cell" + cell;
        p.status = "solved";
        p.executed = true;
        p.success = attempts.back().success;
        p.reason = attempts.back().failure_reason;
        p.cycle_s = 6;
        writer.record_pick(p, attempts);
      } else {
        writer.record_batch(attempts);
      }
      say(std::to_string(seq));
    }
    if (!writer.flush(180)) {
      std::fprintf(stderr, "learning_fleet_cell: the outbox did not empty: %s\n", writer.status().last_error.c_str());
      return 4;
    }
    say("flushed");
  } catch (const std::exception& e) {
    std::fprintf(stderr, "learning_fleet_cell: %s\n", e.what());
    return 1;
  }
  return 0;
}
