// RealTimePacer and RateCounter fed with synthetic clocks: steps due per frame, dropped debt, speed and rates.
#include <gtest/gtest.h>

#include <limits>

#include "core/real_time_pacer.hpp"
#include "framesim/core/error.hpp"

namespace framesim::viewer {
namespace {

/// Steps due over `frames` frames of `frame_seconds` each.
int total_due(RealTimePacer& pacer, int frames, double frame_seconds, int max_steps = 4) {
  int steps = 0;
  for (int i = 0; i < frames; ++i)
    steps += pacer.due(frame_seconds, max_steps);
  return steps;
}

TEST(ViewerRealTimePacer, KeepsUpWhenStepsAreCheap) {
  // Step lengths both shorter and longer than a 60 Hz frame, and not dividing it.
  for (const double h : {1.0 / 240.0, 1.0 / 60.0, 1.0 / 100.0, 0.007, 0.05}) {
    RealTimePacer pacer(h);
    const int steps = total_due(pacer, 60, 1.0 / 60.0);
    EXPECT_NEAR(steps, 1.0 / h, 1.0) << "h " << h;
    EXPECT_NEAR(pacer.speed(), 1.0, 1e-9) << "h " << h;
    EXPECT_TRUE(pacer.keeping_up());
    EXPECT_DOUBLE_EQ(pacer.lag(), 0.0);
  }
  // Exactly one step per frame when the step is the frame.
  RealTimePacer pacer(1.0 / 60.0);
  for (int i = 0; i < 600; ++i)
    ASSERT_EQ(pacer.due(1.0 / 60.0), 1) << "frame " << i;
}

TEST(ViewerRealTimePacer, DropsDebtBeyondMaxStepsAndReportsSlowSpeed) {
  // Each frame lasts four steps of wall time but gets only one step: a simulation at a quarter of real time.
  const double h = 0.01;
  RealTimePacer pacer(h);
  int steps = 0;
  for (int i = 0; i < 200; ++i) {
    const int due = pacer.due(4 * h, 1);
    EXPECT_EQ(due, 1); // dropped, not carried: the debt never grows
    steps += due;
  }
  EXPECT_EQ(steps, 200);
  EXPECT_NEAR(pacer.speed(), 0.25, 1e-9);
  EXPECT_FALSE(pacer.keeping_up());
  EXPECT_NEAR(pacer.lag(), 200 * 3 * h, 1e-9);

  // Catching up again: after a second of cheap frames the window only sees real-time running.
  total_due(pacer, 61, 1.0 / 60.0, 4);
  EXPECT_NEAR(pacer.speed(), 1.0, 1e-9);
  EXPECT_TRUE(pacer.keeping_up());
}

TEST(ViewerRealTimePacer, LongFrameIsCappedAtMaxSteps) {
  RealTimePacer pacer(0.01);
  EXPECT_EQ(pacer.due(1.0), 4);
  EXPECT_EQ(pacer.due(1.0, 10), 10);
  EXPECT_EQ(pacer.due(1.0, 0), 0);
  EXPECT_EQ(pacer.due(1.0, -3), 0);
  // The next short frame owes only its own time, not the dropped seconds.
  EXPECT_EQ(pacer.due(0.015), 1);
  EXPECT_EQ(pacer.due(0.005), 1);
}

TEST(ViewerRealTimePacer, SetTimeStepChangesTheCount) {
  RealTimePacer pacer(0.01);
  EXPECT_EQ(total_due(pacer, 60, 1.0 / 60.0), 100);
  pacer.set_time_step(0.02);
  EXPECT_DOUBLE_EQ(pacer.time_step(), 0.02);
  EXPECT_NEAR(total_due(pacer, 60, 1.0 / 60.0), 50, 1);
  EXPECT_THROW(pacer.set_time_step(0.0), InputError);
  EXPECT_THROW(pacer.set_time_step(-0.1), InputError);
  EXPECT_THROW(pacer.set_time_step(std::numeric_limits<double>::quiet_NaN()), InputError);
  EXPECT_THROW([[maybe_unused]] const RealTimePacer bad(std::numeric_limits<double>::infinity()), InputError);
  EXPECT_DOUBLE_EQ(pacer.time_step(), 0.02);
}

TEST(ViewerRealTimePacer, ZeroNegativeAndNonFiniteWallTimeAreIgnored) {
  RealTimePacer pacer(0.01);
  EXPECT_EQ(pacer.due(0.0), 0);
  EXPECT_EQ(pacer.due(-1.0), 0);
  EXPECT_EQ(pacer.due(std::numeric_limits<double>::quiet_NaN()), 0);
  EXPECT_EQ(pacer.due(std::numeric_limits<double>::infinity()), 0);
  EXPECT_DOUBLE_EQ(pacer.speed(), 1.0); // no data yet
  EXPECT_TRUE(pacer.keeping_up());
  // Nothing was owed by the ignored calls.
  EXPECT_EQ(pacer.due(0.025), 2);
  EXPECT_EQ(pacer.due(0.005), 1);
}

TEST(ViewerRealTimePacer, ResetForgetsDebtLagAndWindow) {
  RealTimePacer pacer(0.01);
  pacer.due(0.5, 1);
  EXPECT_FALSE(pacer.keeping_up());
  pacer.due(0.009);
  pacer.reset();
  EXPECT_DOUBLE_EQ(pacer.lag(), 0.0);
  EXPECT_TRUE(pacer.keeping_up());
  EXPECT_EQ(pacer.due(0.009), 0); // the 9 ms owed before the reset are gone
}

TEST(ViewerRateCounter, SixtyTicksPerSecondReadSixty) {
  RateCounter counter;
  EXPECT_DOUBLE_EQ(counter.rate(0.0), 0.0);
  for (int i = 0; i < 60; ++i)
    counter.tick(10.0 + i / 60.0);
  EXPECT_NEAR(counter.rate(10.0 + 59.0 / 60.0), 60.0, 1e-9);
  // Keeps reading 60 in the steady state, with the window sliding.
  for (int i = 60; i < 600; ++i)
    counter.tick(10.0 + i / 60.0);
  EXPECT_NEAR(counter.rate(10.0 + 599.0 / 60.0), 60.0, 1e-9);
}

TEST(ViewerRateCounter, CountsBatchesAndDecaysWhenTicksStop) {
  RateCounter counter;
  for (int i = 0; i < 120; ++i)
    counter.tick(i / 60.0, 4); // four simulation steps per 60 Hz frame
  const double last = 119.0 / 60.0;
  EXPECT_NEAR(counter.rate(last), 240.0, 1e-9);
  EXPECT_LT(counter.rate(last + 0.5), 240.0);
  EXPECT_DOUBLE_EQ(counter.rate(last + 1.5), 0.0);
}

TEST(ViewerRateCounter, IgnoresBadTicks) {
  RateCounter counter;
  counter.tick(0.0);
  EXPECT_DOUBLE_EQ(counter.rate(0.0), 0.0); // one tick says nothing about a rate
  counter.tick(std::numeric_limits<double>::quiet_NaN());
  counter.tick(0.5, 0);
  counter.tick(0.5, -2);
  counter.tick(0.5);
  counter.tick(0.25); // before the last tick
  EXPECT_NEAR(counter.rate(0.5), 2.0, 1e-12);
  EXPECT_DOUBLE_EQ(counter.rate(std::numeric_limits<double>::infinity()), 0.0);
}

} // namespace
} // namespace framesim::viewer
