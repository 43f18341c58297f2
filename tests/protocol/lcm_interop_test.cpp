// The stock LCM tools interoperate with Aerie: lcm-logger records Aerie traffic of every message
// type, and lcm-logplayer replays that log into an Aerie subscriber that decodes every message.
#include <gtest/gtest.h>
#include <lcm/eventlog.h>
#include <signal.h>
#include <unistd.h>

#include <filesystem>
#include <map>
#include <thread>

#include "protocol/child_process.hpp"
#include "protocol/codec.hpp"
#include "protocol/lcm_bus.hpp"
#include "protocol/udpm_sandbox.hpp"
#include "tests/protocol/sample_messages.hpp"

namespace aerie {
namespace {

using namespace std::chrono_literals;

struct Sent {
  std::string channel;
  std::vector<std::uint8_t> bytes;
  std::function<bool(std::span<const std::uint8_t>)> decodes;
};

template <class... Ts>
std::vector<Sent> every_type(std::tuple<Ts...>*, test::Rng& rng) {
  std::vector<Sent> out;
  (
      [&] {
        for (int i = 0; i < 3; ++i) {
          out.push_back(Sent{std::string("AERIE_TEST_") + Ts::getTypeName(),
                             encode(test::sample<Ts>(rng)),
                             [](std::span<const std::uint8_t> b) { return decode<Ts>(b).ok(); }});
        }
      }(),
      ...);
  return out;
}

std::vector<std::pair<std::string, std::vector<std::uint8_t>>> read_log(const std::string& path) {
  std::vector<std::pair<std::string, std::vector<std::uint8_t>>> events;
  lcm_eventlog_t* log = lcm_eventlog_create(path.c_str(), "r");
  if (log == nullptr) return events;
  while (lcm_eventlog_event_t* ev = lcm_eventlog_read_next_event(log)) {
    const auto* d = static_cast<const std::uint8_t*>(ev->data);
    events.emplace_back(std::string(ev->channel, ev->channellen),
                        std::vector<std::uint8_t>(d, d + ev->datalen));
    lcm_eventlog_free_event(ev);
  }
  lcm_eventlog_destroy(log);
  return events;
}

TEST(LcmInterop, LoggerRecordsAndLogplayerReplaysEveryMessageType) {
  if (!test::udpm_skip_reason().empty()) GTEST_SKIP() << test::udpm_skip_reason();
  ASSERT_TRUE(std::filesystem::exists(LCM_LOGGER)) << "lcm-logger not found: " << LCM_LOGGER;
  ASSERT_TRUE(std::filesystem::exists(LCM_LOGPLAYER)) << "lcm-logplayer not found";
  const std::string url = test::udpm_url(7620);
  const auto dir =
      std::filesystem::temp_directory_path() / ("aerie_interop_" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  const std::string log_path = (dir / "aerie.lcmlog").string();

  test::Rng rng(21);
  const std::vector<Sent> sent = every_type(static_cast<aerie_msgs::AllTypes*>(nullptr), rng);

  {
    LcmBus bus(url);
    ChildProcess logger({LCM_LOGGER, "--lcm-url=" + url, "-c", "AERIE_.*", "--flush-interval=10",
                         "-f", "-q", log_path});
    // Wait until the logger records: publish a warm-up message until it shows up in the file.
    const std::vector<std::uint8_t> warm{0};
    bool recording = false;
    for (int i = 0; i < 250 && !recording; ++i) {
      bus.publish("AERIE_WARMUP", warm);
      std::this_thread::sleep_for(20ms);
      recording = !read_log(log_path).empty();
    }
    ASSERT_TRUE(recording) << "lcm-logger did not record anything in 5 s";
    for (const Sent& s : sent) {
      bus.publish(s.channel, s.bytes);
      std::this_thread::sleep_for(
          1ms);  // pace below what the stock logger is known to keep up with
    }
    std::this_thread::sleep_for(300ms);
    logger.signal(SIGINT);
    ASSERT_TRUE(logger.wait_for(5s).has_value()) << "lcm-logger did not stop on SIGINT";
  }

  std::vector<std::pair<std::string, std::vector<std::uint8_t>>> logged;
  for (auto& ev : read_log(log_path)) {
    if (ev.first != "AERIE_WARMUP") logged.push_back(std::move(ev));
  }
  ASSERT_EQ(logged.size(), sent.size()) << "lcm-logger lost or added messages";
  for (std::size_t i = 0; i < sent.size(); ++i) {
    EXPECT_EQ(logged[i].first, sent[i].channel);
    EXPECT_EQ(logged[i].second, sent[i].bytes) << sent[i].channel;
  }

  // Replay the log into an Aerie subscriber.
  LcmBus bus(url);
  std::map<std::string, const Sent*> by_channel;
  for (const Sent& s : sent) by_channel[s.channel] = &s;
  std::size_t decoded = 0, failed = 0;
  auto sub = bus.subscribe("AERIE_TEST_.*", [&](const BusMessage& m) {
    const auto it = by_channel.find(std::string(m.channel));
    if (it != by_channel.end() && it->second->decodes(m.data)) {
      ++decoded;
    } else {
      ++failed;
    }
  });
  ChildProcess player({LCM_LOGPLAYER, "--lcm-url=" + url, "-s", "4", log_path});
  std::optional<ExitStatus> rc;
  while (!(rc = player.wait_for(1ms))) bus.handle(20ms);
  bus.handle(200ms);
  EXPECT_EQ(rc, 0);
  EXPECT_EQ(failed, 0u);
  EXPECT_EQ(decoded, sent.size());
  std::filesystem::remove_all(dir);
}

}  // namespace
}  // namespace aerie
