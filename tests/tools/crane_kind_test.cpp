// A second crane kind written inside the test suite, through the public interfaces only
// (crane::CraneDefinition, CraneModel, System, channel tables, criteria; optim's drive
// parameterisation; the model-file registry): a pendulum hanging from a cart on a track, with two
// drive channels at once — the cart's acceleration s'' and the rope's length acceleration l''.
// It is simulated, optimised and verified by the same study library and command line as the
// onshore crane: the proof that a new kind needs no change outside its own code and one registry
// entry (docs/architecture.md, "How to add a crane kind").
//
// The model (planar, x along the track, y up, suspension point P = (s, 0) on the cart):
//   reduced ("rigid"): an inextensible rope of prescribed length l(t); q = [s, l, theta],
//     theta'' = -(g sin theta + s'' cos theta + 2 l' theta') / l,
//     rope tension S = m (g cos theta - s'' sin theta - l'' + l theta'^2);
//   full: an elastic, damped rope (stiffness k, damping c) of unstretched length l(t) to a point
//     load N = (x, y); q = [s, l, x, y], m N'' = -S e_PN - m g e_y, S = max(0, k dl + c dl').
// Both forms share their output channels, so the replay of the reduced optimum on the full form
// is the paper's two-model approach in miniature (a stiff rope: the forms nearly agree).
//
// The drive problem: both channels on uniform nodes over [0, T] (piecewise linear), with four
// linear end conditions eliminated exactly (the cart at rest at the target distance D, the rope
// at rest shortened by h): two conditions per channel, on the integral and the double integral.
// Objective: the residual sway, max |x_N - s| over [T, T + T_obs] (the drives are zero after T).
// Constraint: |s'| <= v_max.

#include <cmath>
#include <filesystem>
#include <fstream>
#include <numbers>
#include <string>

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "crane/crane_definition.h"
#include "crane/crane_model.h"
#include "crane/parameter_table.h"
#include "crane/simulator.h"
#include "optim/drive_parameterisation.h"
#include "optim/uniform_layout.h"
#include "tools/cli/cli.h"
#include "tools/io/crane_kinds.h"
#include "tools/io/model_file.h"
#include "tools/study/solve.h"

namespace rfekit {
namespace {

using Eigen::Vector2d;
using Eigen::VectorXd;

struct CartParams {
  double gravity = 9.81;      // m/s^2
  double mass = 1000.0;       // kg, the load
  double length = 10.0;       // m, rope at t = 0
  double stiffness = 2e7;     // N/m, the full form's rope (k)
  double damping = 2e4;       // N s/m, c
  double distance = 5.0;      // m, D: where the cart must stop
  double lift = 1.0;          // m, h: by how much the rope shortens
  double duration = 8.0;      // s, T
  double observe = 10.0;      // s, T_obs after T
  int intervals = 8;          // p of both channels
  double max_acceleration = 3.0;  // m/s^2, |nodal s''| and |nodal l''|
  double max_speed = 1.5;     // m/s, |s'|
  double dt = 1e-3;           // s, RK4 step
};

const crane::ChannelTable& Outputs() {
  static const crane::ChannelTable table{
      {"s", "m", "cart position", true},
      {"s_dot", "m/s", "cart speed", true},
      {"l", "m", "rope length (unstretched)", true},
      {"x_N", "m", "load position along the track", true},
      {"y_N", "m", "load height", true},
      {"sway", "m", "horizontal distance of the load from the cart x_N - s", true},
      {"rope_force", "N", "rope tension", true}};
  return table;
}
enum Out { kS, kSDot, kL, kXN, kYN, kSway, kRopeForce };

class CartModel final : public crane::CraneModel {
 public:
  CartModel(const CartParams& p, const crane::ModelOptions& o) : p_(p), o_(o) {
    full_ = o.form == crane::BoomForm::kFull;
    const int nq = full_ ? 4 : 3;
    x0_ = VectorXd::Zero(2 * nq);
    x0_[1] = p.length;  // l
    if (full_) x0_[3] = -(p.length + p.mass * p.gravity / p.stiffness);  // y at rest, rope stretched
  }
  std::string_view Kind() const override { return "cart_pendulum"; }
  const crane::ModelOptions& Options() const override { return o_; }
  int Modes() const override { return 0; }
  int Elements() const override { return 0; }
  int Dof() const override { return full_ ? 2 : 1; }  // s and l are prescribed
  int StateSize() const override { return static_cast<int>(x0_.size()); }
  std::string StateName(int i) const override { return "x[" + std::to_string(i) + "]"; }
  const crane::ChannelTable& Drives() const override { return drives_; }
  const crane::ChannelTable& Outputs() const override { return rfekit::Outputs(); }
  const crane::ChannelTable& Energies() const override { return energies_; }
  double StartTime() const override { return 0.0; }
  const VectorXd& InitialState() const override { return x0_; }
  double HighestFrequency() const override {
    return full_ ? std::sqrt(p_.stiffness / p_.mass) : std::sqrt(p_.gravity / p_.length);
  }
  double DefaultStep() const override { return p_.dt; }
  double DefaultOutputStep() const override { return 0.05; }
  std::unique_ptr<crane::System> MakeSystem() const override;

  const CartParams& params() const { return p_; }
  bool full() const { return full_; }

 private:
  CartParams p_;
  crane::ModelOptions o_;
  bool full_ = false;
  VectorXd x0_;
  crane::ChannelTable drives_{{"cart", "m/s^2", "cart acceleration s''"},
                              {"hoist", "m/s^2", "rope length acceleration l''"}};
  crane::ChannelTable energies_{{"kinetic", "J", "load"}, {"gravity", "J", "load"}};
};

class CartSystem final : public crane::System {
 public:
  explicit CartSystem(const CartModel& m) : m_(&m) {}
  int StateSize() const override { return m_->StateSize(); }
  void SetDrives(std::span<const optim::DriveFunction> drives) override { drives_ = drives; }
  void StartState(Eigen::Ref<VectorXd> x) override { x = m_->InitialState(); }
  bool Derivative(double t, Eigen::Ref<const VectorXd> x, Eigen::Ref<VectorXd> xdot) override {
    return Evaluate(t, x, xdot.data(), nullptr);
  }
  bool Outputs(double t, Eigen::Ref<const VectorXd> x, Eigen::Ref<VectorXd> y) override {
    return Evaluate(t, x, nullptr, y.data());
  }
  void Energies(double, Eigen::Ref<const VectorXd> x, Eigen::Ref<VectorXd> e) override {
    const CartParams& p = m_->params();
    const int nq = StateSize() / 2;
    Vector2d r, v;
    Load(x, nq, &r, &v);
    e[0] = 0.5 * p.mass * v.squaredNorm();
    e[1] = p.mass * p.gravity * r.y();
  }

 private:
  // The drives act over [0, T]; after T the cart and the rope are held (zero accelerations).
  double Drive(int k, double t) const {
    if (drives_.empty() || t > m_->params().duration) return 0.0;
    return drives_[static_cast<size_t>(k)].Value(t);
  }
  void Load(Eigen::Ref<const VectorXd> x, int nq, Vector2d* r, Vector2d* v) const {
    if (m_->full()) {
      *r = Vector2d(x[2], x[3]);
      *v = Vector2d(x[nq + 2], x[nq + 3]);
    } else {
      const double th = x[2], l = x[1];
      *r = Vector2d(x[0] + l * std::sin(th), -l * std::cos(th));
      *v = Vector2d(x[nq] + x[nq + 1] * std::sin(th) + l * std::cos(th) * x[nq + 2],
                    -x[nq + 1] * std::cos(th) + l * std::sin(th) * x[nq + 2]);
    }
  }
  bool Evaluate(double t, Eigen::Ref<const VectorXd> x, double* xdot, double* y) const {
    const CartParams& p = m_->params();
    const int nq = StateSize() / 2;
    const double a = Drive(0, t), b = Drive(1, t);
    const double s = x[0], l = x[1], s_dot = x[nq], l_dot = x[nq + 1];
    if (!(l > 0.1)) return false;  // the rope wound up
    double S = 0.0, th_ddot = 0.0;
    Vector2d acc = Vector2d::Zero();
    if (m_->full()) {
      const Vector2d d(x[2] - s, x[3]);
      const Vector2d w(x[nq + 2] - s_dot, x[nq + 3]);
      const double len = d.norm();
      const Vector2d e = d / len;
      const double stretch = len - l;
      S = stretch > 0.0 ? std::max(0.0, p.stiffness * stretch + p.damping * (e.dot(w) - l_dot)) : 0.0;
      acc = -S / p.mass * e - Vector2d(0.0, p.gravity);
    } else {
      const double th = x[2], th_dot = x[nq + 2];
      th_ddot = -(p.gravity * std::sin(th) + a * std::cos(th) + 2.0 * l_dot * th_dot) / l;
      S = p.mass * (p.gravity * std::cos(th) - a * std::sin(th) - b + l * th_dot * th_dot);
    }
    if (y != nullptr) {
      Vector2d r, v;
      Load(x, nq, &r, &v);
      y[kS] = s;
      y[kSDot] = s_dot;
      y[kL] = l;
      y[kXN] = r.x();
      y[kYN] = r.y();
      y[kSway] = r.x() - s;
      y[kRopeForce] = S;
    }
    if (xdot != nullptr) {
      for (int i = 0; i < nq; ++i) xdot[i] = x[nq + i];
      xdot[nq] = a;
      xdot[nq + 1] = b;
      if (m_->full()) {
        xdot[nq + 2] = acc.x();
        xdot[nq + 3] = acc.y();
      } else {
        xdot[nq + 2] = th_ddot;
      }
    }
    return true;
  }

  const CartModel* m_;
  std::span<const optim::DriveFunction> drives_;
};

std::unique_ptr<crane::System> CartModel::MakeSystem() const {
  return std::make_unique<CartSystem>(*this);
}

class CartPendulum final : public crane::CraneDefinition {
 public:
  explicit CartPendulum(CartParams p) : p_(p) {}
  std::string_view Kind() const override { return "cart_pendulum"; }
  std::string Title() const override { return "pendulum on a cart (test kind)"; }
  std::vector<std::string> Variants() const override { return {"acceleration"}; }
  const crane::ChannelTable& Outputs() const override { return rfekit::Outputs(); }
  crane::ChannelTable Drives(std::string_view) const override {
    return CartModel(p_, {}).Drives();
  }
  std::vector<crane::NamedTime> Times() const override {
    return {{"T", p_.duration, "end of the motion"},
            {"T_end", p_.duration + p_.observe, "end of the observation"}};
  }
  const rfe::BeamSpec* Boom() const override { return nullptr; }
  std::unique_ptr<crane::CraneModel> Build(const crane::ModelOptions& options) const override {
    crane::ModelOptions o = options;
    o.variant = ResolveVariant(options.variant);
    return std::make_unique<CartModel>(p_, o);
  }
  crane::Criteria DefaultCriteria(std::string_view) const override {
    crane::Criteria c;
    c.objective_name = "sway";
    c.objective = crane::FunctionalSpec::MaxAbsOver(
        "sway", crane::TimeWindow::Closed(p_.duration, p_.duration + p_.observe));
    c.objective_unit = "m";
    c.objective_description = "residual sway after the motion";
    crane::ConstraintSpec speed;
    speed.name = "cart_speed";
    speed.functional = crane::FunctionalSpec::MaxAbsOver("s_dot");
    speed.bound = crane::Bound::kUpper;
    speed.limit = p_.max_speed;
    speed.unit = "m/s";
    speed.scale = 0.05;
    c.constraints.push_back(speed);
    c.metrics.push_back({"final_position", crane::FunctionalSpec::ValueAt("s", p_.duration), "m", "cart at T"});
    c.t_end = p_.duration + p_.observe;
    return c;
  }
  crane::DriveProblem DefaultProblem(const crane::CraneModel& model) const override {
    crane::DriveProblem problem;
    optim::UniformLayout layout;
    layout.t_start = 0.0;
    layout.t_end = p_.duration;
    layout.intervals = p_.intervals;
    auto shared = std::make_shared<optim::UniformLayout>(layout);
    optim::DriveParameterisation& pp = problem.parameterisation;
    for (int k = 0; k < 2; ++k) {
      const crane::Channel& c = model.Drives()[k];
      pp.AddChannel({c.name, c.unit, shared, -p_.max_acceleration, p_.max_acceleration});
    }
    const int n = layout.DecisionSize();
    // Cart: at rest at T (integral of s'' = 0) at the distance D (double integral = D);
    // rope: at rest at T, shortened by h. The eliminated nodes: two inner nodes per channel.
    pp.AddCondition({"cart at rest", pp.ChannelRow(0, layout.IntegralCoefficients(p_.duration)), 0.0, n / 2});
    pp.AddCondition({"cart at D", pp.ChannelRow(0, layout.DoubleIntegralCoefficients(p_.duration)),
                     p_.distance, n / 4});
    pp.AddCondition({"rope at rest", pp.ChannelRow(1, layout.IntegralCoefficients(p_.duration)), 0.0, n + n / 2});
    pp.AddCondition({"rope shortened", pp.ChannelRow(1, layout.DoubleIntegralCoefficients(p_.duration)),
                     -p_.lift, n + n / 4});
    // The naive drive: every free node 0, the end conditions solved by the eliminated ones (two
    // acceleration pulses per channel).
    VectorXd free = VectorXd::Zero(pp.FreeSize());
    problem.initial_decision = pp.Expand(free);
    problem.criteria = DefaultCriteria("acceleration");
    return problem;
  }

 private:
  CartParams p_;
};

std::unique_ptr<crane::CraneDefinition> LoadCart(const crane::ParameterTable& root, const rfe::BeamSpec*) {
  using Rule = crane::NumberRule;
  CartParams p;
  const auto crane_table = root.Subtable("crane", {"kind", "gravity"});
  p.gravity = crane_table->Real("gravity", p.gravity, Rule::Positive("m/s^2"));
  const auto load = root.Subtable("load", {"mass", "length"});
  p.mass = load->Real("mass", p.mass, Rule::Positive("kg"));
  p.length = load->Real("length", p.length, Rule::Positive("m"));
  const auto rope = root.Subtable("rope", {"stiffness", "damping"});
  p.stiffness = rope->Real("stiffness", p.stiffness, Rule::Positive("N/m"));
  p.damping = rope->Real("damping", p.damping, Rule::NonNegative("N s/m"));
  const auto motion = root.Subtable("motion", {"distance", "lift", "duration", "observe", "intervals"});
  p.distance = motion->Real("distance", p.distance, Rule::Any("m"));
  p.lift = motion->Real("lift", p.lift, Rule::Any("m"));
  p.duration = motion->Real("duration", p.duration, Rule::Positive("s"));
  p.observe = motion->Real("observe", p.observe, Rule::Positive("s"));
  p.intervals = motion->Integer("intervals", p.intervals, 4, "uniform sub-intervals", 200);
  if (!(p.lift < p.length - 1.0)) {
    root.FailAtFirstPresent({"motion.lift", "load.length"}, "a lift shorter than the rope less 1 m",
                            crane::FormatNumber(p.lift) + " m");
  }
  return std::make_unique<CartPendulum>(p);
}

// Registers the kind once for the whole test program (the registry is process-wide).
void RegisterCartKind() {
  static const bool registered = [] {
    io::RegisterCraneKind({"cart_pendulum", "pendulum on a cart (test kind)", {"load", "rope", "motion"}, LoadCart});
    return true;
  }();
  (void)registered;
}

constexpr const char* kModelFile = R"([crane]
kind = "cart_pendulum"
[load]
mass = 1000.0
length = 10.0
[rope]
stiffness = 2e7
[motion]
distance = 5.0
lift = 1.0
duration = 8.0
intervals = 8
)";

std::filesystem::path WriteModel(const std::string& name, const std::string& text) {
  const std::filesystem::path dir = std::filesystem::temp_directory_path() / "rfekit_crane_kind_test";
  std::filesystem::create_directories(dir);
  const std::filesystem::path path = dir / name;
  std::ofstream(path) << text;
  return path;
}

// The closed form the kind must reproduce first: a cart accelerating at a constant a from rest
// under a pendulum of length l swings as theta(t) = -(a/g)(1 - cos(w t)), w = sqrt(g/l), in small
// angles. With a/g = 0.01 the nonlinear terms are O(theta^3) ~ 1e-6 relative; 2e-4 m on a sway of
// 0.2 m covers them and the RK4 error at 1 ms.
TEST(CraneKind, TheTestKindReproducesTheSmallAnglePendulum) {
  CartParams p;
  p.duration = 6.0;
  CartPendulum crane(p);
  const auto model = crane.Build({crane::BoomForm::kRigid, 0, 0, ""});
  const double a = 0.0981;  // m/s^2
  std::vector<optim::DriveFunction> drives(2);
  drives[0].SetPiecewiseLinear(Eigen::Vector2d(0.0, p.duration), Eigen::Vector2d(a, a));
  drives[1].SetPiecewiseLinear(Eigen::Vector2d(0.0, p.duration), Eigen::Vector2d(0.0, 0.0));
  crane::Simulator sim(*model, crane.DefaultCriteria(""));
  crane::Trajectory trajectory(model->Outputs());
  crane::TrajectoryRecorder recorder(&trajectory);
  crane::SimulationOptions options;
  options.t_end = p.duration;
  const crane::SimulationResult r = sim.Run(drives, options, &recorder);
  ASSERT_TRUE(r.ok) << r.BriefReport();
  const double w = std::sqrt(p.gravity / p.length);
  double worst = 0.0;
  for (int i = 0; i < trajectory.rows(); ++i) {
    const double t = trajectory.time(i);
    const double theta = -(a / p.gravity) * (1.0 - std::cos(w * t));
    worst = std::max(worst, std::abs(trajectory.value(i, kSway) - p.length * std::sin(theta)));
  }
  EXPECT_LT(worst, 2e-4);
}

// The study library on the new kind: optimise both drives at once on the reduced form, replay
// on the full one. The four end conditions hold exactly for every candidate, so the cart ends at
// rest at D and the rope shortened by h on both forms; the optimiser must cut the naive drive's
// residual sway by far, and the stiff rope makes the replay agree.
TEST(CraneKind, SolveOptimisesTwoDrivesAndVerifiesOnTheFullForm) {
  const CartPendulum crane{CartParams{}};
  study::StudyOptions options;
  options.boom = crane::BoomForm::kRigid;
  options.method = "cobyla";
  options.max_evaluations = 400;
  options.threads = 2;
  study::StudySummary summary;
  study::Solve(options, study::Study{&crane, std::nullopt}, &summary);
  ASSERT_TRUE(summary.ok) << summary.message;
  const study::CaseResult& m = summary.main;
  EXPECT_EQ(m.parameterisation.ChannelCount(), 2);
  EXPECT_EQ(m.parameterisation.FreeSize(), 2 * 9 - 4);
  EXPECT_EQ(m.optimal.drives.size(), 2u);
  const double initial = m.initial.result.objective;
  const double optimal = m.optimal.result.objective;
  EXPECT_GT(initial, 0.05);            // the naive drive sways
  EXPECT_LT(optimal, 0.2 * initial);   // the optimum cuts it to a fifth at least
  EXPECT_TRUE(m.optimal.result.feasible);
  // End conditions: exact elimination, RK4 of a piecewise-linear acceleration (position error of
  // the trapezoid rule on each step, ~1e-9 m here).
  EXPECT_NEAR(m.optimal.result.MetricOr("final_position"), 5.0, 1e-6);
  ASSERT_TRUE(m.verification.result.ok) << m.verification.result.BriefReport();
  EXPECT_EQ(m.verification.model, "full-0");
  // The full form's rope stretches by m g / k = 0.5 mm and its axial mode (sqrt(k/m) = 141 rad/s)
  // is damped: the residual sway of the replay agrees to a few mm with the inextensible rope's.
  EXPECT_NEAR(m.verification.result.objective, optimal, 5e-3);
  // On the full form s is integrated by CVODE (rtol 1e-6): 1e-4 m.
  EXPECT_NEAR(m.verification.result.MetricOr("final_position"), 5.0, 1e-4);
}

// The same kind through the model-file registry and the command line, in process: simulate,
// optimize, verify with the drive file optimize wrote, and the kind's own input errors.
TEST(CraneKind, CommandLineRunsTheRegisteredKind) {
  RegisterCartKind();
  const std::filesystem::path model = WriteModel("cart.toml", kModelFile);
  const std::filesystem::path out = model.parent_path() / "out";
  std::filesystem::remove_all(out);
  ASSERT_EQ(cli::RunCli({"simulate", model.string(), "--boom", "full", "--out", (out / "sim").string(), "--quiet"}), 0);
  const nlohmann::json sim = nlohmann::json::parse(std::ifstream(out / "sim" / "summary.json"));
  EXPECT_EQ(sim["kind"], "cart_pendulum");
  EXPECT_EQ(sim["model_name"], "full-0");
  EXPECT_TRUE(sim.contains("final_position"));
  {
    std::ifstream csv(out / "sim" / "trajectory.csv");
    std::string header;
    std::getline(csv, header);
    EXPECT_EQ(header, "t,s,s_dot,l,x_N,y_N,sway,rope_force");
  }
  // The optimum's sway is 0.16 mm on the rigid pendulum and 0.21 mm on the elastic rope: 27 %
  // apart, above the default 5 % of the agreement check (exit code 3), so the test allows 50 %.
  ASSERT_EQ(cli::RunCli({"optimize", model.string(), "--boom", "rigid", "--max-evaluations", "200",
                         "--verify-tolerance", "50", "--out", (out / "opt").string(), "--quiet"}),
            0);
  const nlohmann::json opt = nlohmann::json::parse(std::ifstream(out / "opt" / "summary.json"));
  EXPECT_EQ(opt["kind"], "cart_pendulum");
  EXPECT_EQ(opt["objective_name"], "sway");
  EXPECT_LT(opt["objective_optimal"].get<double>(), opt["objective_initial"].get<double>());
  EXPECT_EQ(opt["drives"].size(), 2u);
  EXPECT_EQ(opt["decision"].size(), 18u);
  ASSERT_EQ(cli::RunCli({"verify", model.string(), "--drive", (out / "opt" / "drive.csv").string(),
                         "--out", (out / "verify").string(), "--quiet"}),
            0);
  const nlohmann::json verify = nlohmann::json::parse(std::ifstream(out / "verify" / "summary.json"));
  // The replay of drive.csv is the optimum's verification: same drive, same full model.
  EXPECT_DOUBLE_EQ(verify["objective"].get<double>(), opt["verification"]["objective"].get<double>());

  // The kind's own check, reported at the key it names.
  std::string bad_text = kModelFile;
  bad_text.replace(bad_text.find("lift = 1.0"), 10, "lift = 9.5");
  const std::filesystem::path bad = WriteModel("bad.toml", bad_text);
  testing::internal::CaptureStderr();
  EXPECT_EQ(cli::RunCli({"simulate", bad.string(), "--quiet"}), 2);
  EXPECT_THAT(testing::internal::GetCapturedStderr(),
              ::testing::HasSubstr("bad.toml:10:8: error: key 'motion.lift': expected a lift "
                                   "shorter than the rope less 1 m, found 9.5 m"));
  // A drive of another kind is refused.
  const std::filesystem::path onshore_drive =
      WriteModel("onshore_drive.csv", "# kind: onshore\n# variant: torque\nt,torque\n0,0\n9,0\n");
  testing::internal::CaptureStderr();
  EXPECT_EQ(cli::RunCli({"verify", model.string(), "--drive", onshore_drive.string(), "--quiet"}), 2);
  EXPECT_THAT(testing::internal::GetCapturedStderr(), ::testing::HasSubstr("expected a drive of the cart_pendulum crane"));
}

}  // namespace
}  // namespace rfekit
