// The progress line's time-remaining estimate and its duration format.
#include <gtest/gtest.h>

#include "panto/core/progress.h"

namespace panto {
namespace {

TEST(Progress, RemainingTimeComesFromThisProcesssOwnRate) {
  // A fresh run: 25 of 100 done in 10 s leaves 75 at 2.5 per second.
  EXPECT_DOUBLE_EQ(Progress::Remaining(10.0, 0.0, 25.0, 100.0), 30.0);
  // A run resumed at 20: only 5 more were done in those 10 s, so 75 left takes 150 s, not the
  // 30 s a rate over the whole run would claim.
  EXPECT_DOUBLE_EQ(Progress::Remaining(10.0, 20.0, 25.0, 100.0), 150.0);
  // No progress yet, or already past the end: nothing to estimate from, nothing left.
  EXPECT_DOUBLE_EQ(Progress::Remaining(10.0, 25.0, 25.0, 100.0), 0.0);
  EXPECT_DOUBLE_EQ(Progress::Remaining(10.0, 0.0, 120.0, 100.0), 0.0);
}

TEST(Progress, LongDurationsReadInMinutesAndHours) {
  EXPECT_EQ(Progress::FormatDuration(42.04), "42.0 s");
  EXPECT_EQ(Progress::FormatDuration(725.0), "12 min 05 s");
  EXPECT_EQ(Progress::FormatDuration(3725.0), "62 min 05 s");
  EXPECT_EQ(Progress::FormatDuration(7500.0), "2 h 05 min");
}

}  // namespace
}  // namespace panto
