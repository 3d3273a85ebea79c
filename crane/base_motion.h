#pragma once
// Prescribed motions of a crane's surroundings (docs/onshore-crane.md): the heave of a ship deck,
// y(t) = mean + amplitude sin(frequency t + phase) (paper eq. 15). Header-only.

#include <cmath>

namespace rfekit::crane {

struct Heave {
  double mean = 0.0;       // m
  double amplitude = 0.0;  // m, r_d
  double frequency = 0.0;  // rad/s, omega
  double phase = 0.0;      // rad, beta

  double Position(double t) const { return mean + amplitude * std::sin(frequency * t + phase); }
  double Velocity(double t) const {
    return amplitude * frequency * std::cos(frequency * t + phase);
  }
};

}  // namespace rfekit::crane
