// The simulation's monitors on their own: margin entries and stagnation, step by step.
#include <gtest/gtest.h>

#include "ridgeline/planning/RunMonitors.hpp"

namespace rp = ridgeline::planning;
using Entry = rp::MarginMonitor::Entry;

TEST(MarginMonitor, AnEntryIsReportedOncePerEntry) {
  rp::MarginMonitor m(2);  // the static zone and two moving obstacles
  EXPECT_EQ(m.update(0, false, true), Entry::kNone);
  EXPECT_EQ(m.update(1, true, false), Entry::kViolation);
  EXPECT_EQ(m.update(1, true, false), Entry::kNone);       // still inside: the same entry
  EXPECT_EQ(m.update(2, true, false), Entry::kViolation);  // zones are independent
  EXPECT_EQ(m.update(1, false, false), Entry::kNone);
  EXPECT_EQ(m.update(1, true, false), Entry::kViolation);  // entered again
  EXPECT_THROW(m.update(3, true, false), std::out_of_range);
}

TEST(MarginMonitor, AStartInsideAZoneCountsOnlyOnceItWasLeft) {
  rp::MarginMonitor m(0);
  EXPECT_EQ(m.update(0, true, true), Entry::kStartInMargin);
  for (int k = 0; k < 5; ++k) {
    EXPECT_EQ(m.update(0, true, false), Entry::kNone);  // leaving the start zone is no violation
  }
  EXPECT_EQ(m.update(0, false, false), Entry::kNone);
  EXPECT_EQ(m.update(0, true, false), Entry::kViolation);
}

TEST(StagnationMonitor, ProgressWithinTheWindowKeepsItQuiet) {
  rp::StagnationMonitor s;
  s.reset(0.0, 0.0);
  // Closing in by 0.1 m every 0.5 s with min_progress 0.3 m: an improvement every 1.5 s < 2 s window.
  for (int k = 0; k <= 40; ++k) {
    const double t = 0.5 * k;
    EXPECT_FALSE(s.update(t, 10.0 - 0.1 * k, 0.1 * k, 2.0, 0.3)) << "t " << t;
  }
}

TEST(StagnationMonitor, NoProgressForTheWindowIsAStagnationUntilReset) {
  rp::StagnationMonitor s;
  s.reset(10.0, 5.0);
  EXPECT_FALSE(s.update(10.0, 8.0, 5.0, 2.0, 0.3));  // the first distance sets the reference
  EXPECT_FALSE(s.update(11.0, 7.9, 5.5, 2.0, 0.3));  // 0.1 m better: not enough to move it
  const auto stalled = s.update(12.0, 8.2, 6.5, 2.0, 0.3);
  ASSERT_TRUE(stalled);
  EXPECT_NEAR(stalled->progress_m, 0.1, 1e-12);      // 8.0 -> best 7.9
  EXPECT_NEAR(stalled->travelled_m, 1.5, 1e-12);     // driven since the reference (5.0 -> 6.5)
  EXPECT_TRUE(s.update(12.5, 8.2, 6.6, 2.0, 0.3));   // and again every step after
  EXPECT_FALSE(s.update(12.6, 7.5, 6.8, 2.0, 0.3));  // an improvement of 0.5 m moves the reference
  s.reset(13.0, 7.0);                                // a new sub-goal: its first distance is the new reference
  EXPECT_FALSE(s.update(13.0, 9.0, 7.0, 2.0, 0.3));
  EXPECT_FALSE(s.update(14.9, 9.0, 7.1, 2.0, 0.3));
  const auto again = s.update(15.0, 9.0, 7.2, 2.0, 0.3);
  ASSERT_TRUE(again);
  EXPECT_DOUBLE_EQ(again->progress_m, 0.0);
}
