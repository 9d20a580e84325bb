// The GoogleTest fixture of the tests on a real server: one throwaway PostgreSQL server
// (tests/support/postgres_server.h) per test suite, each test in databases of its own.
#pragma once

#include <gtest/gtest.h>

#include <memory>

#include "support/postgres_server.h"

namespace binpick::test {

class WithPostgresServer : public ::testing::Test {
 protected:
  static void SetUpTestSuite() { slot() = std::make_unique<PostgresServer>(); }
  static void TearDownTestSuite() { slot().reset(); }
  static PostgresServer& server() { return *slot(); }

 private:
  static std::unique_ptr<PostgresServer>& slot() {
    static std::unique_ptr<PostgresServer> s;
    return s;
  }
};

}  // namespace binpick::test
