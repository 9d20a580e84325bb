// A throwaway PostgreSQL server for the tests: initdb and pg_ctl on a temporary folder,
// listening on a unix socket in that folder only (no TCP port), stopped and removed by
// the destructor. Run as root (CI, ./x test), the server runs as the postgres user that
// Debian's postgresql package creates, since PostgreSQL refuses to run as root.
//
// Two roles: "binpick" (superuser, trusted on the socket) and "binpick_pw" (password
// "right", checked with SCRAM), for the tests of refused credentials.
#pragma once

#include <string>

namespace binpick::test {

class PostgresServer {
 public:
  // Starts the server; throws std::runtime_error naming the step and its output when
  // the PostgreSQL binaries are missing or the server does not start. A test server
  // skips fsync (the tests are about binpick's guarantees, not the disk's); a `durable`
  // one (benchmarks) flushes its WAL at every commit as a production server does.
  explicit PostgresServer(bool durable = false);
  ~PostgresServer();
  PostgresServer(const PostgresServer&) = delete;
  PostgresServer& operator=(const PostgresServer&) = delete;

  // postgresql://USER@/DATABASE?host=SOCKET_DIR&port=PORT
  std::string url(const std::string& database, const std::string& user = "binpick") const;
  // Creates an empty database and returns its URL.
  std::string new_database(const std::string& name);
  // Runs SQL statements (several, separated by ';') as the superuser; throws on error.
  void sql(const std::string& database, const std::string& statements) const;
  // A single value of a query, as text.
  std::string value(const std::string& database, const std::string& query) const;

  // Stops (fast shutdown) and restarts the same server; clients see their connections
  // break while it is down.
  void stop();
  void start();

  const std::string& socket_dir() const { return dir_; }

 private:
  std::string bin_;  // the folder of initdb and pg_ctl
  std::string dir_;  // the temporary folder: data/ and the socket
  int port_ = 5432;
  bool running_ = false;
  std::string as_server_user(const std::string& command) const;
};

}  // namespace binpick::test
