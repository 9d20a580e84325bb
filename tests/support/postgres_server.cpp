#include "support/postgres_server.h"

#include <glob.h>
#include <libpq-fe.h>
#include <pwd.h>
#include <unistd.h>

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <stdexcept>
#include <vector>

#include "support/scratch_root.h"

namespace binpick::test {
namespace {

// The newest installed server's binaries (Debian: /usr/lib/postgresql/MAJOR/bin).
std::string find_server_bin() {
  glob_t g{};
  std::vector<std::string> found;
  if (::glob("/usr/lib/postgresql/*/bin/initdb", 0, nullptr, &g) == 0) {
    for (size_t i = 0; i < g.gl_pathc; ++i) found.emplace_back(g.gl_pathv[i]);
  }
  ::globfree(&g);
  if (found.empty()) {
    throw std::runtime_error("no PostgreSQL server installed (/usr/lib/postgresql/*/bin/initdb); ./x installs "
                             "postgresql-15");
  }
  std::sort(found.begin(), found.end(), [](const std::string& a, const std::string& b) {
    return std::atoi(a.c_str() + 20) < std::atoi(b.c_str() + 20);  // after "/usr/lib/postgresql/"
  });
  const std::string initdb = found.back();
  return initdb.substr(0, initdb.size() - 7);  // without "/initdb"
}

// Runs a shell command; returns its exit status and output (stdout and stderr).
int run(const std::string& command, std::string* output) {
  FILE* p = ::popen((command + " 2>&1").c_str(), "r");
  if (!p) return -1;
  char buf[4096];
  size_t n;
  while ((n = std::fread(buf, 1, sizeof buf, p)) > 0) output->append(buf, n);
  return ::pclose(p);
}

void must(const std::string& step, const std::string& command) {
  std::string out;
  if (run(command, &out) != 0) throw std::runtime_error("test server: " + step + " failed: " + command + "\n" + out);
}

struct Connection {
  PGconn* c;
  explicit Connection(const std::string& url) : c(PQconnectdb(url.c_str())) {
    if (PQstatus(c) != CONNECTION_OK) {
      const std::string msg = PQerrorMessage(c);
      PQfinish(c);
      throw std::runtime_error("test server: cannot connect to " + url + ": " + msg);
    }
  }
  ~Connection() { PQfinish(c); }
};

}  // namespace

PostgresServer::PostgresServer(bool durable) : bin_(find_server_bin()) {
  try {
    dir_ = binpick::testing::unique_scratch_dir("pg_").string();
  } catch (const std::exception& e) {
    throw std::runtime_error(std::string("test server: cannot make a temporary folder: ") + e.what());
  }
  if (::geteuid() == 0) {
    const passwd* pw = ::getpwnam("postgres");
    if (!pw) throw std::runtime_error("test server: running as root, and there is no postgres user to run the server");
    if (::chown(dir_.c_str(), pw->pw_uid, pw->pw_gid) != 0) throw std::runtime_error("test server: chown " + dir_);
  }
  must("initdb", as_server_user(bin_ + "/initdb -D " + dir_ + "/data -U binpick -A trust --no-sync --no-locale -E UTF8"));
  {
    std::ofstream conf(dir_ + "/data/postgresql.conf", std::ios::app);
    conf << "\nlisten_addresses = ''\nunix_socket_directories = '" << dir_ << "'\nport = " << port_
         << "\nmax_connections = 60\n"
         << (durable ? "shared_buffers = 512MB\nmax_wal_size = 4GB\n" : "fsync = off\nfull_page_writes = off\nshared_buffers = 32MB\n");
    std::ofstream hba(dir_ + "/data/pg_hba.conf", std::ios::trunc);
    hba << "local all binpick_pw scram-sha-256\nlocal all all trust\n";
  }
  start();
  sql("postgres", "CREATE ROLE binpick_pw LOGIN PASSWORD 'right'");
}

PostgresServer::~PostgresServer() {
  std::string out;
  if (running_) run(as_server_user(bin_ + "/pg_ctl -D " + dir_ + "/data -m immediate -w stop"), &out);
  run("rm -rf '" + dir_ + "'", &out);
}

std::string PostgresServer::as_server_user(const std::string& command) const {
  return ::geteuid() == 0 ? "cd / && runuser -u postgres -- " + command : command;
}

void PostgresServer::start() {
  must("pg_ctl start",
       as_server_user(bin_ + "/pg_ctl -D " + dir_ + "/data -l " + dir_ + "/server.log -w -t 60 start"));
  running_ = true;
}

void PostgresServer::stop() {
  must("pg_ctl stop", as_server_user(bin_ + "/pg_ctl -D " + dir_ + "/data -m fast -w -t 60 stop"));
  running_ = false;
}

std::string PostgresServer::url(const std::string& database, const std::string& user) const {
  return "postgresql://" + user + "@/" + database + "?host=" + dir_ + "&port=" + std::to_string(port_);
}

std::string PostgresServer::new_database(const std::string& name) {
  sql("postgres", "CREATE DATABASE " + name);
  return url(name);
}

void PostgresServer::sql(const std::string& database, const std::string& statements) const {
  Connection conn(url(database));
  PGresult* r = PQexec(conn.c, statements.c_str());
  const ExecStatusType st = PQresultStatus(r);
  const std::string msg = PQresultErrorMessage(r);
  PQclear(r);
  if (st != PGRES_COMMAND_OK && st != PGRES_TUPLES_OK) {
    throw std::runtime_error("test server: " + statements + ": " + msg);
  }
}

std::string PostgresServer::value(const std::string& database, const std::string& query) const {
  Connection conn(url(database));
  PGresult* r = PQexec(conn.c, query.c_str());
  std::string out;
  const bool ok = PQresultStatus(r) == PGRES_TUPLES_OK && PQntuples(r) == 1;
  const std::string msg = PQresultErrorMessage(r);
  if (ok) out = PQgetvalue(r, 0, 0);
  PQclear(r);
  if (!ok) throw std::runtime_error("test server: " + query + ": " + msg);
  return out;
}

}  // namespace binpick::test
