// Points per delivered object, by colour (object_color_t): what a Challenge 3 trial scores. The
// default is ../shared/data/MBZIRC.md's estimate, consistent with the paper's results table:
// red 1, green 2, blue 4, yellow 4 (the moving discs), orange 0 (the large objects, which one
// MAV cannot lift). Read from a `points` map of a configuration file (the fleet file):
//   points: {red: 1, green: 2, blue: 4, yellow: 4, orange: 0}
// keys it omits keep their default.
#pragma once

#include <array>
#include <cstdint>
#include <optional>
#include <string>
#include <string_view>

#include "protocol/config.hpp"

namespace aerie {

class PointsTable {
 public:
  PointsTable();

  // Points for a delivered object of colour `colour` (an object_color_t constant); 0 for
  // UNKNOWN or a value outside the constants.
  int points(std::int8_t colour) const;
  void set(std::int8_t colour, int points);

  // The colour's key in the `points` map ("red") and back; nullopt for a word that is none.
  static std::string key(std::int8_t colour);
  static std::optional<std::int8_t> colour(std::string_view key);

  // The `points` map `c` over the defaults. Keys are marked read; the caller refuses the others
  // (Config::reject_unknown). @throws ConfigError naming file, line, column and key for an unknown
  // colour or a value
  //         outside 0..1000.
  static PointsTable from_config(const Config& c);

 private:
  std::array<int, 6> points_{};  // indexed by object_color_t value
};

}  // namespace aerie
