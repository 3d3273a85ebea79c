// rfekit's planar RFE chain beside MuJoCo (Debian's libmujoco-dev 2.2.2) on the identical chain
// (docs/benchmarks.md, "Beside MuJoCo"). Built only when CMake finds MuJoCo; run by hand:
//   build/release/benchmarks/mujoco_chain_benchmark
//
// The chain: the built-in onshore boom (30 m, docs/onshore-crane.md) divided into n = 20, 100, 500
// rfes, pinned at its foot (joint 0 free, no spring), the sde springs c_k and stiffness-
// proportional dampers d_k = beta c_k at joints 1..n, gravity 9.81 m/s^2. Released at rest,
// horizontal: it swings down as a flexible pendulum, exact in large rotations in both codes.
// The MuJoCo model is generated here from the same rfe::RfeModel (as URDF): one body per rfe with
// its mass, centroid and centroidal inertia, hinges about -y (so that the angles and the x-z plane
// map onto rfekit's x-y plane one to one), joint stiffness c_k and damping d_k, no geoms,
// contacts off.
// The two models agree: the benchmark reports the largest relative difference of their
// joint-space mass matrices at a random configuration and of the clamped chains' lowest ten linearised
// frequencies (counters mass_matrix_diff, frequency_diff; round-off expected).
//
// Timed (CPU):
// - one RK4 step of each (MuJoCo's mjINT_RK4; rfekit: four ChainForwardDynamics);
// - the whole 9 s swing with each code's best integrator: MuJoCo's semi-implicit Euler
//   (mjINT_EULER, joint damping implicit) and its "implicit in velocity" integrator
//   (mjINT_IMPLICIT) at a fixed step (range(1) in microseconds, range(2) the mjtIntegrator);
//   rfekit's CVODE BDF with GMRES and the chain's O(n) Newton
//   block as preconditioner (docs/rfe-model.md sec. 11) at a relative tolerance (10^-(range(1) /
//   10)). The counter
//   tip_error is the distance (m) of the tip at t = 9 s from a tight reference (rfekit's CVODE at
//   rtol 1e-10), so that runs can be compared at matched accuracy.
#include <mujoco/mujoco.h>

#include <benchmark/benchmark.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <map>
#include <memory>
#include <random>
#include <sstream>
#include <stdexcept>
#include <string>

#include <Eigen/Core>
#include <Eigen/Eigenvalues>

#include "crane/onshore/onshore_params.h"
#include "rfe/cvode_integrator.h"
#include "rfe/dynamic_system.h"
#include "rfe/planar_chain.h"
#include "rfe/rfe_model.h"

namespace {

using rfekit::rfe::RfeModel;

// "rfe7", "j7": names built without `"literal" + std::string` (GCC 12's -Wrestrict false positive).
std::string Name(const char* prefix, int i) {
  std::string name(prefix);
  name += std::to_string(i);
  return name;
}

constexpr double kGravity = 9.81;  // m/s^2
constexpr double kDuration = 9.0;  // s, the lift's length

RfeModel Chain(int n) {
  rfekit::rfe::BeamSpec spec = rfekit::crane::onshore::OnshoreCraneParams::DefaultBoom();
  spec.elements = n;
  for (rfekit::rfe::BeamSection& s : spec.sections) s.elements = 0;
  return RfeModel::Build(spec);
}

// ---- MuJoCo: the same chain as URDF ---------------------------------------------------------

// URDF, not MJCF: MJCF nests a chain's bodies, and MuJoCo 2.2.2's XML parser refuses nesting
// deeper than about 100 elements; URDF lists links and joints flat. URDF has no joint stiffness
// and MuJoCo's parser has no gravity or contact option for it: those are set on the compiled
// mjModel (Configure).
std::string Urdf(const RfeModel& model) {
  std::ostringstream x;
  x.precision(17);
  x << "<robot name=\"rfe_chain\">\n  <link name=\"base\"/>\n";
  const auto& rfes = model.Rfes();
  const int nb = static_cast<int>(rfes.size());
  for (int i = 0; i < nb; ++i) {
    const rfekit::rfe::RigidElement& r = rfes[static_cast<size_t>(i)];
    // Only the inertia about the hinge (y) acts in the plane; the other two equal it so that the
    // inertia is a valid one.
    x << "  <link name=\"rfe" << i << "\"><inertial><origin xyz=\"" << r.centroid
      << " 0 0\"/><mass value=\"" << r.mass << "\"/><inertia ixx=\"" << r.inertia
      << "\" iyy=\"" << r.inertia << "\" izz=\"" << r.inertia
      << "\" ixy=\"0\" ixz=\"0\" iyz=\"0\"/></inertial></link>\n";
    const double pos = i == 0 ? 0.0 : rfes[static_cast<size_t>(i - 1)].length;
    x << "  <joint name=\"j" << i << "\" type=\"continuous\"><parent link=\""
      << (i == 0 ? std::string("base") : Name("rfe", i - 1))
      << "\"/><child link=\"rfe" << i << "\"/><origin xyz=\"" << pos
      << " 0 0\"/><axis xyz=\"0 -1 0\"/></joint>\n";
  }
  x << "</robot>\n";
  return x.str();
}

// Gravity along -z, contacts off, the sde springs and dampers on joints 1..n.
void Configure(const RfeModel& model, mjModel* m) {
  m->opt.gravity[0] = 0.0;
  m->opt.gravity[1] = 0.0;
  m->opt.gravity[2] = -kGravity;
  m->opt.disableflags |= mjDSBL_CONTACT;
  const int nb = model.ElementCount() + 1;
  if (m->njnt != nb || m->nv != nb) {
    throw std::runtime_error("the MuJoCo chain has " + std::to_string(m->njnt) +
                             " joints, expected " + std::to_string(nb));
  }
  for (int i = 0; i < nb; ++i) {
    const int j = mj_name2id(m, mjOBJ_JOINT, Name("j", i).c_str());
    if (j < 0) throw std::runtime_error("joint " + Name("j", i) + " missing");
    const int dof = m->jnt_dofadr[j];
    const double c = i == 0 ? 0.0 : model.Sdes()[static_cast<size_t>(i - 1)].stiffness;
    const double d = i == 0 ? 0.0 : model.Sdes()[static_cast<size_t>(i - 1)].damping;
    m->jnt_stiffness[j] = c;
    m->qpos_spring[m->jnt_qposadr[j]] = 0.0;
    m->dof_damping[dof] = d;
    m->dof_armature[dof] = 0.0;
    m->dof_frictionloss[dof] = 0.0;
  }
}

struct MjDeleter {
  void operator()(mjModel* m) const { mj_deleteModel(m); }
  void operator()(mjData* d) const { mj_deleteData(d); }
};
using MjModelPtr = std::unique_ptr<mjModel, MjDeleter>;
using MjDataPtr = std::unique_ptr<mjData, MjDeleter>;

MjModelPtr LoadMujoco(const RfeModel& model) {
  const std::string xml = Urdf(model);
  auto vfs = std::make_unique<mjVFS>();
  mj_defaultVFS(vfs.get());
  if (mj_makeEmptyFileVFS(vfs.get(), "chain.urdf", static_cast<int>(xml.size())) != 0) {
    throw std::runtime_error("mj_makeEmptyFileVFS failed");
  }
  const int file = mj_findFileVFS(vfs.get(), "chain.urdf");
  std::memcpy(vfs->filedata[file], xml.data(), xml.size());
  char error[1000] = "";
  mjModel* m = mj_loadXML("chain.urdf", vfs.get(), error, sizeof error);
  mj_deleteVFS(vfs.get());
  if (m == nullptr) throw std::runtime_error(std::string("mj_loadXML: ") + error);
  MjModelPtr model_ptr(m);
  Configure(model, m);
  return model_ptr;
}

// The tip (x, z) in MuJoCo's frame = (x, y) in rfekit's: the last rfe's frame origin plus its
// length along its x axis (xmat row-major: world = xmat local).
Eigen::Vector2d MujocoTip(const RfeModel& model, const mjModel* m, const mjData* d) {
  const int b = mj_name2id(m, mjOBJ_BODY, Name("rfe", model.ElementCount()).c_str());
  const double length = model.Rfes().back().length;
  return {d->xpos[3 * b] + d->xmat[9 * b] * length, d->xpos[3 * b + 2] + d->xmat[9 * b + 6] * length};
}

// ---- rfekit: the chain as a first-order system with its Newton-block preconditioner --------

class ChainOde final : public rfekit::rfe::OdeSystem {
 public:
  explicit ChainOde(const RfeModel& model)
      : model_(&model),
        ws_(model),
        factor_(model),
        nb_(model.ElementCount() + 1),
        armature_(Eigen::VectorXd::Zero(nb_)),
        w_(nb_) {}
  int StateSize() const override { return 2 * nb_; }
  bool Derivative(double, Eigen::Ref<const Eigen::VectorXd> x,
                  Eigen::Ref<Eigen::VectorXd> xdot) override {
    xdot.head(nb_) = x.tail(nb_);
    rfekit::rfe::ChainForwardDynamics(*model_, ws_, x.head(nb_), x.tail(nb_),
                                      Eigen::Vector2d(0.0, -kGravity), {}, none_, xdot.tail(nb_));
    return true;
  }
  // (H + gamma D + gamma^2 K) by the armature recursion (docs/rfe-model.md sec. 11).
  bool HasPreconditioner() const override { return true; }
  bool PreconditionerSetup(double, Eigen::Ref<const Eigen::VectorXd> x, double gamma) override {
    gamma_ = gamma;
    for (int k = 1; k < nb_; ++k) {
      const auto& s = model_->Sdes()[static_cast<size_t>(k - 1)];
      armature_[k] = gamma * s.damping + gamma * gamma * s.stiffness;
    }
    rfekit::rfe::ChainArmatureFactorize(*model_, x.head(nb_), armature_, false, factor_);
    return true;
  }
  bool PreconditionerSolve(Eigen::Ref<const Eigen::VectorXd> r,
                           Eigen::Ref<Eigen::VectorXd> z) override {
    const auto r_q = r.head(nb_), r_v = r.tail(nb_);
    w_[0] = 0.0;
    for (int k = 1; k < nb_; ++k) {
      const auto& s = model_->Sdes()[static_cast<size_t>(k - 1)];
      w_[k] = -gamma_ * (s.damping * r_v[k] + s.stiffness * (r_q[k] + gamma_ * r_v[k]));
    }
    rfekit::rfe::ChainArmatureSolve(*model_, factor_, w_, w_);
    z.tail(nb_) = r_v + w_;
    z.head(nb_) = r_q + gamma_ * z.tail(nb_);
    return true;
  }
  Eigen::Vector2d Tip(const Eigen::VectorXd& x) {
    rfekit::rfe::ChainKinematics(*model_, Eigen::Vector2d::Zero(), x.head(nb_), x.tail(nb_), ws_);
    return ws_.joint[static_cast<size_t>(nb_)];
  }

 private:
  const RfeModel* model_;
  rfekit::rfe::PlanarChainWorkspace ws_;
  rfekit::rfe::ChainArmatureFactor factor_;
  int nb_;
  Eigen::VectorXd armature_, w_;
  Eigen::VectorXd none_;
  double gamma_ = 0.0;
};

// CVODE (Krylov, the chain's preconditioner) over the 9 s from rest, horizontal: the tip at the end.
Eigen::Vector2d RfekitSwing(const RfeModel& model, double rtol, rfekit::rfe::IntegrationSummary* s) {
  ChainOde ode(model);
  rfekit::rfe::CvodeOptions o;
  o.rtol = rtol;
  o.atol = rtol * 1e-3;  // rad, rad/s: the sde angles are ~1e-3 rad
  o.linear_solver = rfekit::rfe::CvodeLinearSolver::kKrylov;
  rfekit::rfe::CvodeIntegrator cvode(o);
  Eigen::VectorXd x = Eigen::VectorXd::Zero(ode.StateSize());
  *s = cvode.Integrate(ode, 0.0, kDuration, x);
  return ode.Tip(x);
}

const Eigen::Vector2d& ReferenceTip(int n) {
  static std::map<int, Eigen::Vector2d> cache;
  auto it = cache.find(n);
  if (it == cache.end()) {
    const RfeModel model = Chain(n);
    rfekit::rfe::IntegrationSummary s;
    it = cache.emplace(n, RfekitSwing(model, 1e-10, &s)).first;
    if (s.termination != rfekit::rfe::IntegrationTermination::kSuccess) {
      throw std::runtime_error("reference run failed: " + s.message);
    }
  }
  return it->second;
}

// Largest relative differences of the two codes' mass matrices at a random configuration and of
// the clamped chains' lowest ten linearised frequencies (K = diag(c), the mass matrix at q = 0).
void Agreement(const RfeModel& model, const mjModel* m, benchmark::State& state) {
  const int nb = model.ElementCount() + 1;
  MjDataPtr d(mj_makeData(m));
  rfekit::rfe::PlanarChainWorkspace ws(model);
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> u(-0.3, 0.3);
  double mass_diff = 0.0, freq_diff = 0.0;
  for (const bool random : {true, false}) {
    Eigen::VectorXd q = Eigen::VectorXd::Zero(nb);
    if (random) {
      for (int i = 0; i < nb; ++i) q[i] = u(rng);
    }
    for (int i = 0; i < nb; ++i) d->qpos[i] = q[i];
    // The mass matrix alone (mj_forward would also warn about the huge accelerations of the
    // random sde angles).
    mj_kinematics(m, d.get());
    mj_comPos(m, d.get());
    mj_crb(m, d.get());
    Eigen::MatrixXd h_mj(nb, nb), h(nb, nb);
    mj_fullM(m, h_mj.data(), d->qM);  // symmetric: row or column major alike
    rfekit::rfe::ChainMassMatrix(model, ws, q, h);
    if (random) {
      mass_diff = (h_mj - h).cwiseAbs().maxCoeff() / h.cwiseAbs().maxCoeff();
      continue;
    }
    Eigen::VectorXd c(nb - 1);
    for (int k = 0; k + 1 < nb; ++k) c[k] = model.Sdes()[static_cast<size_t>(k)].stiffness;
    const Eigen::MatrixXd k = c.asDiagonal();
    // As H v = mu K v with mu = 1/omega^2: K is diagonal and well conditioned, so the largest mu
    // (the lowest frequencies) come out to round-off; K v = omega^2 H v would pass H's condition
    // (~1e12 at n = 500) on to them.
    using Solver = Eigen::GeneralizedSelfAdjointEigenSolver<Eigen::MatrixXd>;
    const Solver a(h.bottomRightCorner(nb - 1, nb - 1), k, Eigen::EigenvaluesOnly);
    const Solver b(h_mj.bottomRightCorner(nb - 1, nb - 1), k, Eigen::EigenvaluesOnly);
    const int low = std::min(10, nb - 1);  // the lowest ten: the largest mu, at the tail
    const Eigen::ArrayXd w_a = a.eigenvalues().tail(low).array().rsqrt();
    const Eigen::ArrayXd w_b = b.eigenvalues().tail(low).array().rsqrt();
    freq_diff = ((w_a - w_b) / w_a).abs().maxCoeff();
  }
  state.counters["mass_matrix_diff"] = mass_diff;
  state.counters["frequency_diff"] = freq_diff;
}

// ---- benchmarks ------------------------------------------------------------------------------

void BM_MujocoRk4Step(benchmark::State& state) {
  const RfeModel model = Chain(static_cast<int>(state.range(0)));
  MjModelPtr m = LoadMujoco(model);
  m->opt.integrator = mjINT_RK4;
  // The cost of a step does not depend on it; stable at n = 500 (the sde dampers' fastest
  // eigenvalue there is about -2e10 1/s).
  m->opt.timestep = 1e-12;
  MjDataPtr d(mj_makeData(m.get()));
  for (auto _ : state) {
    mj_step(m.get(), d.get());
    benchmark::DoNotOptimize(d->qpos[0]);
  }
  Agreement(model, m.get(), state);
}

void BM_RfekitRk4Step(benchmark::State& state) {
  const RfeModel model = Chain(static_cast<int>(state.range(0)));
  ChainOde ode(model);
  const int size = ode.StateSize();
  Eigen::VectorXd x = Eigen::VectorXd::Zero(size), k1(size), k2(size), k3(size), k4(size),
                  tmp(size);
  const double h = 1e-12;  // as MuJoCo's
  double t = 0.0;
  for (auto _ : state) {  // the classical RK4 step, written out
    ode.Derivative(t, x, k1);
    tmp = x + 0.5 * h * k1;
    ode.Derivative(t + 0.5 * h, tmp, k2);
    tmp = x + 0.5 * h * k2;
    ode.Derivative(t + 0.5 * h, tmp, k3);
    tmp = x + h * k3;
    ode.Derivative(t + h, tmp, k4);
    x += (h / 6.0) * (k1 + 2.0 * k2 + 2.0 * k3 + k4);
    t += h;
    benchmark::DoNotOptimize(x.data());
  }
}

// The 9 s swing with MuJoCo at step range(1) microseconds with integrator range(2) (mjtIntegrator).
void BM_MujocoSwing(benchmark::State& state) {
  const int n = static_cast<int>(state.range(0));
  const RfeModel model = Chain(n);
  MjModelPtr m = LoadMujoco(model);
  m->opt.timestep = static_cast<double>(state.range(1)) * 1e-6;
  m->opt.integrator = static_cast<int>(state.range(2));
  MjDataPtr d(mj_makeData(m.get()));
  const long steps = std::lround(kDuration / m->opt.timestep);
  Eigen::Vector2d tip = Eigen::Vector2d::Zero();
  for (auto _ : state) {
    mj_resetData(m.get(), d.get());
    for (long k = 0; k < steps; ++k) mj_step(m.get(), d.get());
    mj_forward(m.get(), d.get());
    tip = MujocoTip(model, m.get(), d.get());
  }
  state.counters["steps"] = static_cast<double>(steps);
  state.counters["tip_error"] = std::isfinite(tip.norm()) ? (tip - ReferenceTip(n)).norm() : -1.0;
}

// The 9 s swing with rfekit's CVODE (Krylov, the O(n) Newton block) at rtol 10^-(range(1) / 10).
void BM_RfekitSwing(benchmark::State& state) {
  const int n = static_cast<int>(state.range(0));
  const RfeModel model = Chain(n);
  const double rtol = std::pow(10.0, -static_cast<double>(state.range(1)) / 10.0);
  rfekit::rfe::IntegrationSummary s;
  Eigen::Vector2d tip = Eigen::Vector2d::Zero();
  for (auto _ : state) tip = RfekitSwing(model, rtol, &s);
  if (s.termination != rfekit::rfe::IntegrationTermination::kSuccess) {
    state.SkipWithError(s.message.c_str());
    return;
  }
  state.counters["steps"] = static_cast<double>(s.steps);
  state.counters["rhs"] = static_cast<double>(s.rhs_evaluations);
  state.counters["tip_error"] = (tip - ReferenceTip(n)).norm();
}

BENCHMARK(BM_MujocoRk4Step)->Arg(20)->Arg(100)->Arg(500)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_RfekitRk4Step)->Arg(20)->Arg(100)->Arg(500)->Unit(benchmark::kMicrosecond);
// Semi-implicit Euler at steps of 9 ms and 4.5 ms (and 1 ms below n = 500: the n = 500 run would
// take minutes). mjINT_IMPLICIT at n = 20, 100 only: it costs 3-4x Euler there for the same tip
// error, and at n = 500 it overflows mjData's default stack (its dense nv x nv derivatives).
BENCHMARK(BM_MujocoSwing)
    ->ArgsProduct({{20, 100, 500}, {9000, 4500}, {mjINT_EULER}})
    ->Unit(benchmark::kMillisecond)
    ->Iterations(1);
BENCHMARK(BM_MujocoSwing)
    ->ArgsProduct({{20, 100}, {1000}, {mjINT_EULER}})
    ->Unit(benchmark::kMillisecond)
    ->Iterations(1);
BENCHMARK(BM_MujocoSwing)
    ->ArgsProduct({{20, 100}, {9000, 4500}, {mjINT_IMPLICIT}})
    ->Unit(benchmark::kMillisecond)
    ->Iterations(1);
// rtol 1e-4, 3e-5, 1e-5, 1e-6.
BENCHMARK(BM_RfekitSwing)
    ->ArgsProduct({{20, 100, 500}, {40, 45, 50, 60}})
    ->Unit(benchmark::kMillisecond)
    ->Iterations(1);

}  // namespace

BENCHMARK_MAIN();
