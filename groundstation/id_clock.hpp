// Ids of the ground station's missions and commands: unique and increasing, also across restarts
// of the ground station, because they follow the executor's clock ([us]).
#pragma once

#include <algorithm>
#include <cstdint>

#include "protocol/executor.hpp"

namespace aerie {

class IdClock {
 public:
  // @pre executor outlives the IdClock.
  explicit IdClock(const Executor& executor) : executor_(executor) {}

  // max(previous + 1, now in us).
  std::int64_t next() {
    last_ = std::max(last_ + 1, to_utime(executor_.now()));
    return last_;
  }

 private:
  const Executor& executor_;
  std::int64_t last_ = 0;
};

}  // namespace aerie
