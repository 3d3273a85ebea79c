#pragma once
// Shared helpers of the crane tests: parameter variants, drives and criteria of the onshore
// crane, and a validity check of trajectories.

#include <numbers>
#include <string>
#include <utility>
#include <string_view>
#include <vector>

#include <Eigen/Core>
#include <gtest/gtest.h>

#include "crane/crane_definition.h"
#include "crane/onshore/onshore_crane.h"
#include "crane/onshore/onshore_model.h"
#include "crane/onshore/onshore_params.h"
#include "crane/simulator.h"
#include "optim/drive_function.h"

namespace rfekit::crane::testing {

using onshore::OnshoreCraneParams;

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

// The optimum reported by an independent research simulation of the proposed model (beta = pi/2;
// docs/onshore-crane.md), in units of m_N g r_b.
inline std::vector<double> ReferenceOptimum() {
  return {0.2797, 0.1000, 0.7000, 0.9000, 1.3000, 0.6000, 0.3000, 0.2000};
}

// Model options of each boom form (variant "" = the kind's default, torque). Functions rather
// than designated initialisers: omitting ModelOptions::variant (a std::string without a default
// member initialiser) in a designated initialiser trips GCC 12's -Wmissing-field-initializers.
inline ModelOptions Rigid(std::string variant = {}) {
  ModelOptions o;
  o.form = BoomForm::kRigid;
  o.variant = std::move(variant);
  return o;
}
inline ModelOptions Modal(int modes, int elements = 0, std::string variant = {}) {
  ModelOptions o;
  o.form = BoomForm::kModal;
  o.modes = modes;
  o.elements = elements;
  o.variant = std::move(variant);
  return o;
}
inline ModelOptions Full(int elements = 0, std::string variant = {}) {
  ModelOptions o;
  o.form = BoomForm::kFull;
  o.elements = elements;
  o.variant = std::move(variant);
  return o;
}

// A drive equal to `value` at every t (in the unit of the drive channel: m_N g r_b for the torque
// variant, rad/s^2 for the acceleration variant): two equal knots, held constant outside them.
inline optim::DriveFunction ConstantDrive(double value) {
  optim::DriveFunction f;
  f.SetPiecewiseLinear(Eigen::Vector2d(0.0, 1.0), Eigen::Vector2d(value, value));
  return f;
}

// The three-phase lift drive of the nodal decision [M_0..M_{n1}, M_{n1+2}..M_{n1+n2+1}] in the
// unit of the variant's drive channel (one drive function: the onshore crane has one channel).
inline std::vector<optim::DriveFunction> LiftDrives(const OnshoreCraneParams& p,
                                                    const std::vector<double>& decision,
                                                    bool torque_variant = true) {
  const Eigen::Map<const Eigen::VectorXd> d(decision.data(),
                                            static_cast<Eigen::Index>(decision.size()));
  return {onshore::LiftLayout(p, torque_variant).Build(d)};
}

// The kind's own drive problem on `model` (its initial drive and criteria).
inline DriveProblem Problem(const onshore::OnshoreModel& model) {
  return onshore::OnshoreCrane(model.Params()).Problem(model);
}

// The model's initial drive (the torque list or the naive acceleration trapezoid).
inline std::vector<optim::DriveFunction> InitialDrives(const onshore::OnshoreModel& model) {
  const DriveProblem problem = Problem(model);
  return problem.parameterisation.Build(problem.initial_decision);
}

// The paper's functional, constraints, metrics and checks for the model's variant.
inline Criteria DefaultCriteria(const onshore::OnshoreModel& model) {
  return Problem(model).criteria;
}

// The check of that name in a result, or null.
inline const ConstraintValue* FindCheck(const SimulationResult& r, std::string_view name) {
  for (const ConstraintValue& c : r.checks) {
    if (c.name == name) return &c;
  }
  return nullptr;
}

// The validity checks every trajectory of the suite must pass: the rope never pushes, the deck
// never pulls (checked at every accepted step by the simulator; a check's value is the minimum
// force over the run).
inline ::testing::AssertionResult PhysicallyValid(const SimulationResult& r) {
  if (!r.ok) return ::testing::AssertionFailure() << "run failed: " << r.BriefReport();
  const ConstraintValue* rope = FindCheck(r, "rope_never_pushed");
  const ConstraintValue* deck = FindCheck(r, "deck_never_pulled");
  if (rope == nullptr || deck == nullptr) {
    return ::testing::AssertionFailure() << "checks rope_never_pushed / deck_never_pulled missing: "
                                         << r.BriefReport();
  }
  if (!rope->satisfied || !(rope->value >= 0.0)) {
    return ::testing::AssertionFailure() << "rope pushed: min rope force " << rope->value;
  }
  if (!deck->satisfied || !(deck->value >= 0.0)) {
    return ::testing::AssertionFailure() << "deck pulled: min contact force " << deck->value;
  }
  if (!r.valid) return ::testing::AssertionFailure() << "run not valid: " << r.BriefReport();
  return ::testing::AssertionSuccess();
}

}  // namespace rfekit::crane::testing
