// Copyright 2026 The splinemesh Authors. Licensed under the Apache License 2.0.
//
// Times the decoder's stages into a DecodeTimings, when one is asked for
// (DecodeOptions::timings); costs nothing otherwise.
#ifndef SPLINEMESH_CORE_STAGE_CLOCK_H_
#define SPLINEMESH_CORE_STAGE_CLOCK_H_

#include <chrono>

#include "splinemesh/splinemesh.h"

namespace splinemesh {

class StageClock {
 public:
  explicit StageClock(DecodeTimings* timings) : timings_(timings) {
    if (timings_ == nullptr) return;
    *timings_ = DecodeTimings();
    start_ = last_ = Clock::now();
  }
  // Adds the time since the previous lap (or the start) to `stage`.
  void Lap(double DecodeTimings::*stage) {
    if (timings_ == nullptr) return;
    const Clock::time_point now = Clock::now();
    timings_->*stage += Ms(last_, now);
    last_ = now;
  }
  void Finish() {
    if (timings_ != nullptr) timings_->total = Ms(start_, Clock::now());
  }

 private:
  using Clock = std::chrono::steady_clock;
  static double Ms(Clock::time_point a, Clock::time_point b) {
    return std::chrono::duration<double, std::milli>(b - a).count();
  }
  DecodeTimings* timings_;
  Clock::time_point start_, last_;
};

}  // namespace splinemesh

#endif  // SPLINEMESH_CORE_STAGE_CLOCK_H_
