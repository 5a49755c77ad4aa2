// What the schedule's tests share (test_set_point.cpp, test_schedule_export.cpp): the segment and
// the paths they ramp along.
#pragma once

#include "hyperarm/schedule.hpp"

namespace hyperarm::testing {

// A segment whose principal branch reaches 1 rad (c = 1), straight at rest, on the sine-Gordon plant.
inline SegmentSpec soft_segment(int N) {
  SegmentSpec s = default_scenario();
  s.plant.c = 1.0;
  s.space = SpaceScheme::spectral;
  s.N = N;
  s.rod.model = PlantModel::sine_gordon;
  s.initial_shape = {};
  return s;
}

// From 0 to 1 rad by designs + 1 equally spaced set points.
inline ScheduleSpec ramp(int designs, double rate, double lag) {
  ScheduleSpec p{.rate = rate, .lag = lag};
  p.tips.clear();
  for (int i = 0; i <= designs; ++i) p.tips.push_back(static_cast<double>(i) / designs);
  return p;
}

}  // namespace hyperarm::testing
