// One corrupt stamp costs one item; a clock that jumps keeps every item.
#include <gtest/gtest.h>

#include <vector>

#include "munes/core/stamp_outliers.hpp"

namespace {

struct Item {
  double stamp = 0;
};

std::vector<double> released(const std::vector<double>& stamps, std::size_t* dropped) {
  munes::StampOutlierFilter<Item> filter;
  std::vector<double> out;
  for (double s : stamps)
    if (auto r = filter.push({s})) out.push_back(r->stamp);
  if (auto r = filter.finish()) out.push_back(r->stamp);
  *dropped = filter.dropped();
  return out;
}

TEST(StampOutliers, ACorruptStampCostsThatItemAlone) {
  std::size_t dropped = 0;
  EXPECT_EQ(released({0.0, 0.1, 0.2, 4294967295.0, 0.3, 0.4}, &dropped),
            (std::vector<double>{0.0, 0.1, 0.2, 0.3, 0.4}));
  EXPECT_EQ(dropped, 1u);
}

TEST(StampOutliers, AClockSetForwardKeepsEveryItem) {
  std::size_t dropped = 0;
  EXPECT_EQ(released({0.0, 0.1, 3600.2, 3600.3}, &dropped),
            (std::vector<double>{0.0, 0.1, 3600.2, 3600.3}));
  EXPECT_EQ(dropped, 0u);
}

TEST(StampOutliers, TimeGoingBackIsLeftToTheConsumer) {
  // A clock set back: the filter passes the items on; the odometry then
  // refuses the stamps that go backwards, as it always has, with a warning.
  std::size_t dropped = 0;
  EXPECT_EQ(released({10.0, 10.1, 5.0, 5.1}, &dropped).size(), 4u);
  EXPECT_EQ(dropped, 0u);
}

TEST(StampOutliers, TheLastItemIsReleasedAtTheEnd) {
  std::size_t dropped = 0;
  EXPECT_EQ(released({1.0}, &dropped), (std::vector<double>{1.0}));
  EXPECT_TRUE(released({}, &dropped).empty());
}

}  // namespace
