// A real LCM subscriber for the run-folder test (demo_artefacts.sh): reads an LCM log file for
// how many messages each channel holds, listens on URL (every channel) while lcm-logplayer
// replays that file, and prints per channel "CHANNEL received/expected". It prints "listening"
// once subscribed (start the player after that), and stops when every channel has its count or
// after QUIET_S seconds without a message. Exit 0 when every channel of the log arrived
// complete and nothing else did; 1 otherwise; 2 on bad usage.
//
// usage: lcm_channel_counter URL LOGFILE [QUIET_S]
#include <lcm/lcm-cpp.hpp>

#include <cstdio>
#include <cstdlib>
#include <map>
#include <string>

int main(int argc, char** argv) {
  if (argc < 3) {
    std::fprintf(stderr, "usage: lcm_channel_counter URL LOGFILE [QUIET_S]\n");
    return 2;
  }
  const int quiet_s = argc > 3 ? std::atoi(argv[3]) : 20;
  std::map<std::string, long> expected;
  {
    lcm::LogFile log(argv[2], "r");
    if (!log.good()) {
      std::fprintf(stderr, "lcm_channel_counter: cannot read the LCM log %s\n", argv[2]);
      return 2;
    }
    while (const lcm::LogEvent* ev = log.readNextEvent()) ++expected[ev->channel];
  }
  long total = 0;
  for (const auto& [channel, n] : expected) total += n;
  lcm::LCM bus(argv[1]);
  if (!bus.good()) {
    std::fprintf(stderr, "lcm_channel_counter: cannot open %s\n", argv[1]);
    return 2;
  }
  struct Counts {
    std::map<std::string, long> by_channel;
    long total = 0;
  } heard;
  lcm::Subscription* sub = bus.subscribeFunction(
      ".*",
      +[](const lcm::ReceiveBuffer*, const std::string& channel, Counts* c) {
        ++c->by_channel[channel];
        ++c->total;
      },
      &heard);
  sub->setQueueCapacity(1000000);
  std::printf("listening on %s for %ld messages on %zu channels\n", argv[1], total,
              expected.size());
  std::fflush(stdout);
  int silent_s = 0;
  while (heard.total < total && silent_s < quiet_s) {
    const int r = bus.handleTimeout(1000);
    if (r < 0) {
      std::fprintf(stderr, "lcm_channel_counter: LCM failed while receiving\n");
      return 1;
    }
    silent_s = r == 0 ? silent_s + 1 : 0;
  }
  // Whatever else is already waiting (a message the log does not have would show here).
  while (bus.handleTimeout(200) > 0) {
  }
  const std::map<std::string, long>& received = heard.by_channel;
  bool ok = total > 0;
  for (const auto& [channel, n] : expected) {
    const auto it = received.find(channel);
    const long got = it != received.end() ? it->second : 0;
    std::printf("%s %ld/%ld\n", channel.c_str(), got, n);
    ok = ok && got == n;
  }
  for (const auto& [channel, n] : received) {
    if (expected.count(channel)) continue;
    std::printf("%s %ld/0 (not in the log)\n", channel.c_str(), n);
    ok = false;
  }
  std::printf("%s: %ld of %ld messages received\n", ok ? "PASS" : "FAIL", heard.total, total);
  return ok ? 0 : 1;
}
