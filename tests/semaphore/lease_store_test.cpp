#include "semaphore/lease_store.hpp"

#include <gtest/gtest.h>

#include <fstream>

#include "tests/semaphore/semaphore_fixture.hpp"

namespace aerie {
namespace {

using namespace std::chrono_literals;
using testing::TempDir;

const Time t0 = Time{} + 1000s;

TEST(LeaseStore, BadPathThrowsNamingTheFile) {
  const std::filesystem::path bad = "/nonexistent-dir/aerie/semaphore.db";
  try {
    LeaseStore store(bad);
    FAIL() << "no exception";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find(bad.string()), std::string::npos) << e.what();
  }
}

TEST(LeaseStore, NotADatabaseThrowsNamingTheFile) {
  TempDir dir;
  const auto file = dir.path() / "junk.db";
  std::ofstream(file) << "this is not an SQLite database, just some text that is long enough";
  try {
    LeaseStore store(file);
    FAIL() << "no exception";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find(file.string()), std::string::npos) << e.what();
  }
}

TEST(LeaseStore, SecondServerOnTheSameFileIsRefused) {
  TempDir dir;
  const auto file = dir.path() / "s.db";
  LeaseStore first(file);
  try {
    LeaseStore second(file);
    FAIL() << "no exception";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find(file.string()), std::string::npos) << e.what();
  }
}

TEST(LeaseStore, GrantsEndsAndQueuePersistAcrossReopen) {
  TempDir dir;
  const auto file = dir.path() / "s.db";
  {
    LeaseStore s(file);
    EXPECT_EQ(s.last_token(), 0);
    EXPECT_FALSE(s.open_lease());
    s.enqueue({1, 11, t0});
    s.enqueue({2, 21, t0 + 1s});
    s.enqueue({3, 31, t0 + 2s});
    const Lease a = s.grant({1, 11, t0}, t0 + 3s, 20s);
    EXPECT_EQ(a.token, 1);
    EXPECT_EQ(a.expiry, t0 + 23s);
    s.end(a.token, t0 + 5s, "released");
    const Lease b = s.grant({2, 21, t0 + 1s}, t0 + 5s, 20s);
    EXPECT_EQ(b.token, 2);
  }
  LeaseStore s(file);
  EXPECT_EQ(s.last_token(), 2);
  ASSERT_TRUE(s.open_lease());
  EXPECT_EQ(s.open_lease()->agent_id, 2);
  EXPECT_EQ(s.open_lease()->token, 2);
  ASSERT_EQ(s.queue().size(), 1u);
  EXPECT_EQ(s.queue()[0].agent_id, 3);
  const auto log = s.grants();
  ASSERT_EQ(log.size(), 2u);
  EXPECT_EQ(log[0].end_reason, "released");
  EXPECT_EQ(*log[0].ended, t0 + 5s);
  EXPECT_FALSE(log[1].ended);
  EXPECT_EQ(s.last_request_ids().at(3), 31);
  EXPECT_EQ(s.last_granted_request_ids().at(2), 21);
}

TEST(LeaseStore, SchemaRefusesASecondOpenLease) {
  TempDir dir;
  LeaseStore s(dir.path() / "s.db");
  s.grant({1, 1, t0}, t0, 20s);
  EXPECT_THROW(s.grant({2, 1, t0}, t0, 20s), std::runtime_error);
  EXPECT_EQ(s.last_token(), 1);  // the failed grant rolled back
  ASSERT_TRUE(s.open_lease());
  EXPECT_EQ(s.open_lease()->agent_id, 1);
}

TEST(LeaseStore, EndingALeaseThatIsNotOpenThrows) {
  TempDir dir;
  LeaseStore s(dir.path() / "s.db");
  const Lease a = s.grant({1, 1, t0}, t0, 20s);
  s.end(a.token, t0 + 1s, "released");
  EXPECT_THROW(s.end(a.token, t0 + 2s, "released"), std::runtime_error);
}

}  // namespace
}  // namespace aerie
