#pragma once
// Internal: the constant data of an OnshoreCrane shared by its right-hand sides.

#include <memory>

#include <Eigen/Core>

#include "crane/onshore_crane.h"
#include "crane/onshore_forces.h"
#include "modal/modal_basis.h"
#include "rfe/rfe_model.h"

namespace rfekit::crane {

struct OnshoreCrane::Impl {
  OnshoreCraneParams params;
  OnshoreCraneOptions options;
  internal::CraneConstants constants;
  rfe::RfeModel model;                // the RFE boom (every form; kFull: the rfe planar chain)
  modal::ModalBasis basis;            // m = 0 for kRigid and kFull
  InitialEquilibrium equilibrium;
  Eigen::VectorXd x0;
  int n_q = 4;
  double omega_max = 0.0;
};

namespace internal {
std::unique_ptr<OnshoreSystem> MakeOnshoreSystem(const OnshoreCrane& crane, const Drive& drive);
}  // namespace internal

}  // namespace rfekit::crane
