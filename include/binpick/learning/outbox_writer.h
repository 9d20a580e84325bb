// A cell's writer to a shared experience store (ExperienceLog on a server) that keeps
// the cell picking when the store does not answer.
//
// Every record goes first into the cell's outbox, a small SQLite file of its own, and is
// durable there when record() returns (one local fsync; the store is never waited for).
// A background thread sends the outbox to the store in the order it was written,
// consecutive attempts in one transaction, and removes what the store has acknowledged.
// When the store is unreachable, slow or refuses the cell (a schema to migrate), the
// records wait in the outbox and the thread retries with a growing pause (up to
// max_retry_s); the planner keeps the priority set it has.
//
// Nothing is lost: a record leaves the outbox only after the store's COMMIT returned.
// Nothing is stored twice: records carry their uids from the moment they are queued, so a
// batch sent again after a crash between the store's COMMIT and the outbox's delete (or
// after a lost acknowledgement) is recognised by the store and skipped.
//
// A process killed at any instant keeps its outbox; the next OutboxWriter on the same
// file sends what is left before anything new. One outbox file belongs to one writer at a
// time (a second one is refused while the first is open).
//
// Usage (a pick loop):
//   OutboxOptions o;
//   o.outbox = "/var/lib/binpick/cell7.outbox";
//   OutboxWriter writer("postgresql://cell7@fleet-db/binpick", o);
//   planner_options.pick_recorder = [&](const PickRecord& p, const std::vector<AttemptRecord>& a) {
//     writer.record_pick(p, a);
//   };
#pragma once

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "binpick/learning/attempt.h"
#include "binpick/learning/experience_log.h"

namespace binpick {

struct OutboxOptions {
  std::string outbox;       // the cell's outbox file (SQLite), created when missing
  LogOpenOptions store;     // how the store is opened (connect timeout, migrate)
  int max_batch = 1000;     // attempts per store transaction when catching up
  double retry_s = 0.25;    // the first pause after a failure; doubles up to max_retry_s
  double max_retry_s = 5;
};

// What an operator's screen shows of a writer.
struct OutboxStatus {
  std::int64_t queued_records = 0;  // picks and attempts in the outbox, not yet in the store
  std::int64_t sent_records = 0;    // sent by this writer since it started
  bool store_reachable = false;     // the last call to the store succeeded
  std::string last_error;           // why the last call to the store failed, if it did
  // Messages the writer could not read back from its outbox (damaged text, a field
  // missing): set aside in the outbox file's outbox_rejected table, unchanged and with
  // the reason, so that the records after them still reach the store. Not sent; an
  // operator recovers them from that table. The last one's reason names its message.
  std::int64_t rejected_messages = 0;
  std::string last_rejected;
};

class OutboxWriter {
 public:
  // Opens (or creates) the outbox and starts sending; does not wait for the store.
  // Throws InputError for an outbox that is not one (a foreign or damaged file, one
  // opened by another writer) or for a `store` that is not a server location.
  OutboxWriter(const std::string& store, const OutboxOptions& options);
  // Stops the sender after its current call; what is unsent stays in the outbox.
  ~OutboxWriter();
  OutboxWriter(const OutboxWriter&) = delete;
  OutboxWriter& operator=(const OutboxWriter&) = delete;

  // Durable in the outbox when they return; fill empty uids and times (the times are
  // the cell's, not the store's). Throw InputError for an invalid record, as
  // ExperienceLog does, before anything is queued.
  void record(const AttemptRecord& attempt);
  void record_batch(const std::vector<AttemptRecord>& attempts);
  void record_pick(const PickRecord& pick, const std::vector<AttemptRecord>& attempts);

  // Waits until the outbox is empty (everything is in the store) or `timeout_s` has
  // passed; returns whether it is empty.
  bool flush(double timeout_s);
  OutboxStatus status() const;

  struct State;

 private:
  std::unique_ptr<State> state_;
};

}  // namespace binpick
