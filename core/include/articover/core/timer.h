#pragma once
// Wall-clock intervals for the timings articover reports (plan times, bench cases, sweeps): the
// monotonic steady clock, never the system clock, so that a clock change cannot make a step
// take negative time.
#include <chrono>

namespace articover {

using SteadyClock = std::chrono::steady_clock;

/// Milliseconds from a to b.
inline double MsBetween(SteadyClock::time_point a, SteadyClock::time_point b) {
  return std::chrono::duration<double, std::milli>(b - a).count();
}

/// Milliseconds and seconds since t0.
inline double MsSince(SteadyClock::time_point t0) { return MsBetween(t0, SteadyClock::now()); }
inline double SecondsSince(SteadyClock::time_point t0) {
  return std::chrono::duration<double>(SteadyClock::now() - t0).count();
}

}  // namespace articover
