#include "protocol/lcm_log_writer.hpp"

#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <lcm/lcm-cpp.hpp>
#include <string>
#include <vector>

#include "protocol/inprocess_bus.hpp"
#include "protocol/lockstep_executor.hpp"

namespace aerie {
namespace {

using namespace std::chrono_literals;

std::vector<std::uint8_t> bytes(const std::string& s) { return {s.begin(), s.end()}; }

struct Logged {
  std::int64_t utime;
  std::string channel, data;
};

std::vector<Logged> read_log(const std::filesystem::path& file) {
  lcm::LogFile log(file.string(), "r");
  EXPECT_TRUE(log.good()) << file;
  std::vector<Logged> out;
  while (const lcm::LogEvent* ev = log.readNextEvent())
    out.push_back(
        {ev->timestamp, ev->channel,
         std::string(static_cast<const char*>(ev->data), static_cast<std::size_t>(ev->datalen))});
  return out;
}

std::filesystem::path temp_dir() {
  auto d = std::filesystem::temp_directory_path() /
           ("aerie-lcmlog-" + std::to_string(::getpid()) + "-" +
            ::testing::UnitTest::GetInstance()->current_test_info()->name());
  std::filesystem::remove_all(d);
  std::filesystem::create_directories(d);
  return d;
}

TEST(LcmLogWriter, WritesWhatTheBusDeliversWithTheClocksTimeForLcmsLogReader) {
  const auto dir = temp_dir();
  LockstepExecutor ex;
  InProcessBus bus(ex);
  LcmLogWriter writer(bus, dir / "bus.lcmlog", [&ex] { return ex.now(); });
  const Time t0 = ex.now();
  bus.publish("AERIE_STATUS", bytes("one"));
  ex.run();
  ex.run_for(250ms);
  bus.publish("AERIE_ODOMETRY", bytes(std::string("two\0three", 9)));
  bus.publish("OTHER", bytes("not matched"));
  ex.run();
  EXPECT_FALSE(std::filesystem::exists(dir / "bus.lcmlog")) << "only commit() puts it there";
  EXPECT_EQ(writer.commit(), 2u);
  const std::vector<Logged> got = read_log(dir / "bus.lcmlog");
  ASSERT_EQ(got.size(), 2u);
  EXPECT_EQ(got[0].channel, "AERIE_STATUS");
  EXPECT_EQ(got[0].data, "one");
  EXPECT_EQ(got[0].utime, to_utime(t0));
  EXPECT_EQ(got[1].channel, "AERIE_ODOMETRY");
  EXPECT_EQ(got[1].data, std::string("two\0three", 9));
  EXPECT_EQ(got[1].utime, to_utime(t0 + 250ms));
  EXPECT_EQ(writer.channels().at("AERIE_STATUS"), 1u);
  EXPECT_EQ(writer.channels().count("OTHER"), 0u);
  EXPECT_THROW(writer.commit(), std::runtime_error);
  std::filesystem::remove_all(dir);
}

TEST(LcmLogWriter, LeavesNoFileWithoutCommitAndStopsListeningAtCommit) {
  const auto dir = temp_dir();
  LockstepExecutor ex;
  InProcessBus bus(ex);
  {
    LcmLogWriter writer(bus, dir / "a.lcmlog", [&ex] { return ex.now(); });
    bus.publish("AERIE_X", bytes("x"));
    ex.run();
    EXPECT_EQ(writer.messages(), 1u);
  }
  EXPECT_TRUE(std::filesystem::is_empty(dir)) << "neither the log nor its temporary";
  LcmLogWriter writer(bus, dir / "b.lcmlog", [&ex] { return ex.now(); });
  EXPECT_EQ(writer.commit(), 0u);
  bus.publish("AERIE_X", bytes("after"));
  ex.run();
  EXPECT_EQ(writer.messages(), 0u);
  EXPECT_TRUE(read_log(dir / "b.lcmlog").empty());
  std::filesystem::remove_all(dir);
}

TEST(LcmLogWriter, RefusesAFolderItCannotWriteNamingTheFile) {
  LockstepExecutor ex;
  InProcessBus bus(ex);
  try {
    LcmLogWriter writer(bus, "/no/such/dir/bus.lcmlog", [&ex] { return ex.now(); });
    FAIL() << "no exception";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("/no/such/dir/bus.lcmlog"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace aerie
