#pragma once
// Shared helpers of the crane tests: parameter variants and a validity check of trajectories.

#include <numbers>

#include <gtest/gtest.h>

#include "crane/onshore_params.h"
#include "crane/onshore_simulator.h"

namespace rfekit::crane::testing {

// Every dissipative element off: rope, luffing rope, contact, friction, drum, boom.
inline OnshoreCraneParams Undamped(OnshoreCraneParams p) {
  p.rope.damping_time = 0.0;
  p.luffing.damping = 0.0;
  p.deck.contact_damping = 0.0;
  p.deck.friction_coefficient = 0.0;
  p.winch.viscous_damping = 0.0;
  p.boom.damping_ratio.reset();
  p.boom.sde_damping_time.reset();
  return p;
}

inline double StaticTorque(const OnshoreCraneParams& p) {
  return p.load.mass * p.gravity * p.winch.radius;  // N m
}

// The optimum of MODELS.md 4.5 (beta = pi/2), in units of m_N g r_b.
inline std::vector<double> ReferenceOptimum() {
  return {0.2797, 0.1000, 0.7000, 0.9000, 1.3000, 0.6000, 0.3000, 0.2000};
}

// The validity checks every trajectory of the suite must pass: the rope never pushes, the deck
// never pulls (checked at every accepted step by the simulator).
inline ::testing::AssertionResult PhysicallyValid(const SimulationResult& r) {
  if (!r.ok) return ::testing::AssertionFailure() << "run failed: " << r.BriefReport();
  if (!r.rope_never_pushed || r.min_rope_force < 0.0) {
    return ::testing::AssertionFailure() << "rope pushed: min rope force " << r.min_rope_force;
  }
  if (!r.deck_never_pulled || r.min_contact_force < 0.0) {
    return ::testing::AssertionFailure() << "deck pulled: min contact force " << r.min_contact_force;
  }
  return ::testing::AssertionSuccess();
}

}  // namespace rfekit::crane::testing
