// Test helper: records heavy in-process traffic (odometry_t, position.x = header.seq) into a
// telemetry database until killed, and writes the committed message count after every commit as
// one line on a file descriptor. Usage: aerie-test-recorder-writer DB FD BATCH_ROWS
#include <unistd.h>

#include <cstdio>
#include <cstdlib>
#include <exception>
#include <string>

#include "aerie_msgs/odometry_t.hpp"
#include "groundstation/recorder.hpp"
#include "protocol/inprocess_bus.hpp"
#include "protocol/message_io.hpp"
#include "protocol/realtime_executor.hpp"

int main(int argc, char** argv) {
  if (argc != 4) {
    std::fprintf(stderr, "usage: %s DB FD BATCH_ROWS\n", argv[0]);
    return 2;
  }
  try {
    const int fd = std::atoi(argv[2]);
    aerie::RealtimeExecutor ex;
    aerie::InProcessBus bus(ex);
    aerie::RecorderOptions o;
    o.database = argv[1];
    o.batch_rows = static_cast<std::size_t>(std::stoul(argv[3]));
    o.batch_period = std::chrono::milliseconds(20);
    aerie::Recorder rec(bus, ex, o);
    rec.on_commit = [fd](const aerie::RecorderStats& s) {
      const std::string line = std::to_string(s.committed_messages) + "\n";
      if (::write(fd, line.data(), line.size()) < 0) std::_Exit(3);
    };
    aerie::Publisher<aerie_msgs::odometry_t> odo(bus, ex, "AERIE_ODOMETRY", 2);
    std::function<void()> feed = [&] {
      for (int i = 0; i < 500; ++i) {
        aerie_msgs::odometry_t m{};
        m.agent_id = 2;
        m.position.x = static_cast<double>(odo.last_seq() + 1);
        odo.publish(m);
      }
      ex.post(feed);
    };
    ex.post(feed);
    ex.run();
  } catch (const std::exception& e) {
    std::fprintf(stderr, "aerie-test-recorder-writer: %s\n", e.what());
    return 1;
  }
  return 0;
}
