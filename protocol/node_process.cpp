#include "protocol/node_process.hpp"

#include <spdlog/spdlog.h>

#include <boost/asio/signal_set.hpp>
#include <csignal>
#include <exception>

#include "protocol/exit_codes.hpp"

namespace aerie {

int run_node_process(const NodeProcessOptions& options, const NodeSetup& setup) {
  try {
    RealtimeExecutor executor;
    LcmBus bus(options.bus_url);
    bus.attach(executor);
    const std::shared_ptr<void> nodes = setup(bus, executor);
    boost::asio::signal_set signals(executor.io_context(), SIGINT, SIGTERM);
    signals.async_wait([&](const boost::system::error_code& ec, int signo) {
      if (!ec) spdlog::info("signal {}: stopping", signo);
      executor.stop();
    });
    if (options.duration_s) {
      executor.run_for(from_seconds(*options.duration_s));
    } else {
      executor.run();
    }
    return kExitOk;
  } catch (const std::exception& e) {
    spdlog::error("{}", e.what());
    return exit_code_of(e);
  }
}

int run_sim_node_process(const NodeProcessOptions& options, const Roster& roster,
                         const SimNodeSetup& setup) {
  return run_node_process(options, [&](Bus& bus, RealtimeExecutor& ex) -> std::shared_ptr<void> {
    struct Held {
      std::unique_ptr<SimClockExecutor> clock;
      std::shared_ptr<void> nodes;  // destroyed before the clock they run on
    };
    auto held = std::make_shared<Held>();
    held->clock = std::make_unique<SimClockExecutor>(ex, bus, roster);
    held->nodes = setup(bus, *held->clock, ex);
    return held;
  });
}

}  // namespace aerie
