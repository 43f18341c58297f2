#include "protocol/points_table.hpp"

#include <cctype>

#include "aerie_msgs/object_color_t.hpp"
#include "protocol/enum_names.hpp"

namespace aerie {

using C = aerie_msgs::object_color_t;

PointsTable::PointsTable() {
  set(C::RED, 1);
  set(C::GREEN, 2);
  set(C::BLUE, 4);
  set(C::YELLOW, 4);
  set(C::ORANGE, 0);
}

int PointsTable::points(std::int8_t colour) const {
  if (colour <= C::UNKNOWN || colour > C::ORANGE) return 0;
  return points_[static_cast<std::size_t>(colour)];
}

void PointsTable::set(std::int8_t colour, int points) {
  if (colour > C::UNKNOWN && colour <= C::ORANGE)
    points_[static_cast<std::size_t>(colour)] = points;
}

std::string PointsTable::key(std::int8_t colour) {
  std::string name = constant_name<C>(colour);
  for (char& c : name) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return name;
}

std::optional<std::int8_t> PointsTable::colour(std::string_view key) {
  for (std::int8_t c = C::UNKNOWN + 1; c <= C::ORANGE; ++c)
    if (PointsTable::key(c) == key) return c;
  return std::nullopt;
}

PointsTable PointsTable::from_config(const Config& c) {
  PointsTable t;
  for (std::int8_t colour = C::RED; colour <= C::ORANGE; ++colour) {
    const std::string k = key(colour);
    const int v = c.get_or<int>(k, t.points(colour));
    if (v < 0 || v > 1000) throw c.error(k, "must be in 0..1000");
    t.set(colour, v);
  }
  return t;
}

}  // namespace aerie
