// A second process on the bus, for the multi-process tests: announces itself on READY until the
// first message arrives on --in, then re-publishes every message it receives on --in, byte for
// byte, on --out; exits 0 after --count messages, 1 on timeout.
#include <CLI/CLI.hpp>
#include <cstdint>
#include <vector>

#include "protocol/lcm_bus.hpp"
#include "protocol/realtime_executor.hpp"

int main(int argc, char** argv) {
  CLI::App app{"aerie-test-bus-peer: echoes bus messages from one channel to another"};
  std::string url, in = "PING", out = "PONG", ready = "READY";
  int count = 1;
  double timeout_s = 20;
  app.add_option("--url", url)->required();
  app.add_option("--in", in);
  app.add_option("--out", out);
  app.add_option("--ready", ready);
  app.add_option("--count", count);
  app.add_option("--timeout", timeout_s);
  CLI11_PARSE(app, argc, argv);

  aerie::RealtimeExecutor ex;
  aerie::LcmBus bus(url);
  bus.attach(ex);
  int echoed = 0;
  bool started = false;
  auto sub = bus.subscribe(in, [&](const aerie::BusMessage& m) {
    started = true;
    bus.publish(out, m.data);
    if (++echoed == count) ex.stop();
  });
  const std::vector<std::uint8_t> hello{'h', 'i'};
  auto announce = ex.every(std::chrono::milliseconds(20), [&] {
    if (!started) bus.publish(ready, hello);
  });
  auto give_up = ex.after(aerie::from_seconds(timeout_s), [&] { ex.stop(); });
  ex.run();
  return echoed == count ? 0 : 1;
}
