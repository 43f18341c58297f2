// The event log's filter: words and MAV ids, levels, newest first.
#include "console/events_view.hpp"

#include <gtest/gtest.h>

namespace aerie::console {
namespace {

std::vector<Event> events() {
  return {{1, {}, EventLevel::kInfo, 1, "agent 1 state (none) -> EXPLORE"},
          {2, {}, EventLevel::kWarning, 2, "agent 2 estimator DEGRADED"},
          {3, {}, EventLevel::kInfo, 0, "ground station heard"},
          {4, {}, EventLevel::kError, 2, "agent 2 lost"}};
}

std::vector<std::uint64_t> seqs(const std::vector<const Event*>& shown) {
  std::vector<std::uint64_t> out;
  for (const Event* e : shown) out.push_back(e->seq);
  return out;
}

TEST(EventsView, ShowsNewestFirstAndFiltersByWordsIdsAndLevel) {
  const auto all = events();
  EXPECT_EQ(seqs(shown_events(all, {}, 10)), (std::vector<std::uint64_t>{4, 3, 2, 1}));
  EXPECT_EQ(seqs(shown_events(all, {}, 2)), (std::vector<std::uint64_t>{4, 3}));
  EXPECT_EQ(seqs(shown_events(all, {"2"}, 10)), (std::vector<std::uint64_t>{4, 2}));
  EXPECT_EQ(seqs(shown_events(all, {"agent DEGRADED"}, 10)), (std::vector<std::uint64_t>{2}));
  EXPECT_EQ(seqs(shown_events(all, {"", EventLevel::kWarning}, 10)),
            (std::vector<std::uint64_t>{4, 2}));
  EXPECT_EQ(seqs(shown_events(all, {"lost", EventLevel::kError}, 10)),
            (std::vector<std::uint64_t>{4}));
  EXPECT_TRUE(shown_events(all, {"nothing-like-this"}, 10).empty());
}

}  // namespace
}  // namespace aerie::console
