#include "tools/drive_input.h"

#include <cmath>

#include <Eigen/Core>

#include "tools/onshore_problem.h"

namespace rfekit::tools {

optim::DriveFunction DriveFromCsv(const DriveCsv& csv, const optim::ThreePhaseLayout& layout) {
  const Eigen::Map<const Eigen::VectorXd> t(csv.t.data(), static_cast<Eigen::Index>(csv.t.size()));
  const Eigen::Map<const Eigen::VectorXd> v(csv.value.data(),
                                            static_cast<Eigen::Index>(csv.value.size()));
  const Eigen::VectorXd nodes = layout.NodeTimes();
  if (t.size() == nodes.size() &&
      (t - nodes).cwiseAbs().maxCoeff() <= 1e-9 * (1.0 + nodes.cwiseAbs().maxCoeff()) &&
      std::abs(v[layout.n1] - v[layout.n1 + 1]) <= 1e-12 * (1.0 + std::abs(v[layout.n1]))) {
    return layout.Build(layout.NodesToDecision(v));
  }
  optim::DriveFunction f;
  if (layout.interpolation == optim::DriveInterpolation::kCubicSpline) {
    f.SetCubicSpline(t, v, optim::EndCondition::kNatural, optim::EndCondition::kNatural);
  } else {
    f.SetPiecewiseLinear(t, v);
  }
  return f;
}

optim::DriveFunction InitialDriveFunction(const crane::OnshoreCraneParams& params,
                                          crane::DriveVariant variant) {
  return LiftLayout(params, variant).Build(InitialDecision(params, variant));
}

double DriveUnitScale(const crane::OnshoreCraneParams& params, crane::DriveVariant variant) {
  return variant == crane::DriveVariant::kTorque
             ? params.load.mass * params.gravity * params.winch.radius
             : 1.0;
}

}  // namespace rfekit::tools
