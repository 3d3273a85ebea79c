#pragma once
// The functional and constraint library (docs/architecture.md; the paper's eqs. 5-6): quantities of
// a motion evaluated WHILE integrating, from the output channels at every accepted step, so that no
// candidate of an optimisation stores its trajectory.
//
//   FunctionalSpec   what to compute: a statistic of one output channel over a time window —
//                    MaxOver, MinOver, MaxAbsOver, ValueAt, AbsValueAt, RmsOver, IntegralOver —
//                    or a kind-specific functional (a CustomFunctional, e.g. the time of lift-off).
//   ConstraintSpec   a functional with a bound (value <= limit or value >= limit), its penalty
//                    scale, a tolerance and the verification margin by which an optimisation on a
//                    reduced model tightens it so that the optimum stays feasible on the full model.
//   Criteria         the objective, the constraints, the reported metrics and the plausibility
//                    checks of a run: what a crane kind proposes (its defaults) and what a model
//                    file's [objective] / [[constraint]] tables change.
//   CriteriaEvaluator  the running evaluation of a Criteria over one integration (used by
//                    crane::Simulator): allocation-free per step, identical functionals shared.
//
// Sampling: on the accepted integration steps (plus the exact time of a ValueAt, from the step's
// dense output), with times within 1e-9 (relative) of a window's end counted as on it.

#include <cstdint>
#include <functional>
#include <limits>
#include <memory>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "crane/channel.h"

namespace rfekit::crane {

inline constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
inline constexpr double kInfinity = std::numeric_limits<double>::infinity();

// A time interval [begin, end] or [begin, end) in s.
struct TimeWindow {
  double begin = -kInfinity;
  double end = kInfinity;
  bool end_open = false;

  static TimeWindow All() { return {}; }
  static TimeWindow Closed(double begin, double end) { return {begin, end, false}; }
  static TimeWindow HalfOpen(double begin, double end) { return {begin, end, true}; }
  // t inside, with `eps` (s) of slack at the ends (an open end excludes t >= end - eps).
  bool Contains(double t, double eps) const {
    return t >= begin - eps && (end_open ? t < end - eps : t <= end + eps);
  }
  std::string ToString() const;  // "[0, 9) s", "the whole run"
};

enum class Statistic {
  kMax,         // max of the channel over the window (and the time it is reached)
  kMin,         // min over the window
  kMaxAbs,      // max of |channel| over the window
  kValueAt,     // the channel at one time (window.end); window.begin is ignored
  kAbsValueAt,  // |channel| at one time
  kRms,         // root mean square over the window, trapezoidal in time
  kIntegral,    // integral over the window, trapezoidal in time
  kCustom,      // a kind-specific functional (FunctionalSpec::custom)
};
const char* ToString(Statistic statistic);  // "max", "min", "max_abs", "value_at", ...

// One sample of a run, as functionals see it.
struct Sample {
  double t = 0.0;                 // s
  const double* outputs = nullptr;  // the output channels at t
  std::int64_t step = 0;          // 0 at the initial state, then 1, 2, ... per accepted step
};

// A kind-specific functional: sees every sample, reports a value (and a time, NaN when it has
// none). One object per simulator; must not allocate in Observe.
class CustomFunctional {
 public:
  virtual ~CustomFunctional() = default;
  virtual void Reset() = 0;
  virtual void Observe(const Sample& sample) = 0;
  virtual double Value() const = 0;
  virtual double Time() const { return kNaN; }
};
using CustomFunctionalFactory =
    std::function<std::unique_ptr<CustomFunctional>(const ChannelTable& outputs)>;

struct FunctionalSpec {
  Statistic statistic = Statistic::kMax;
  std::string channel;  // an output channel (not used by kCustom)
  TimeWindow window;
  CustomFunctionalFactory custom;  // kCustom only
  std::string description;         // kCustom: what it computes, for people

  static FunctionalSpec MaxOver(std::string channel, TimeWindow window = TimeWindow::All());
  static FunctionalSpec MinOver(std::string channel, TimeWindow window = TimeWindow::All());
  static FunctionalSpec MaxAbsOver(std::string channel, TimeWindow window = TimeWindow::All());
  static FunctionalSpec ValueAt(std::string channel, double t);
  static FunctionalSpec AbsValueAt(std::string channel, double t);
  static FunctionalSpec RmsOver(std::string channel, TimeWindow window = TimeWindow::All());
  static FunctionalSpec IntegralOver(std::string channel, TimeWindow window = TimeWindow::All());
  static FunctionalSpec Custom(std::string description, CustomFunctionalFactory factory);

  // "max of elongation_ratio over [0, 9) s", "y_N at t = 9 s".
  std::string Describe() const;
  // Unit of the value for a channel of unit `unit` (the integral multiplies by s).
  std::string ValueUnit(const std::string& unit) const;
};

enum class Bound { kUpper, kLower };  // value <= limit, value >= limit

struct ConstraintSpec {
  std::string name;             // how reports name it ("final_height"); unique in a Criteria
  FunctionalSpec functional;
  Bound bound = Bound::kUpper;
  double limit = 0.0;           // unit of the value
  std::string unit;             // unit of the value (for reports)
  double scale = 1.0;           // > 0, unit of the value: violations are measured in it (penalty)
  double tolerance = 0.0;       // >= 0: satisfied when within limit +- tolerance
  double margin = 0.0;          // >= 0: tightening on the reduced model in an optimisation
  std::string description;      // for people: "load above y_min at t_B (paper eq. 18)"

  bool Satisfied(double value) const {
    return bound == Bound::kUpper ? value <= limit + tolerance : value >= limit - tolerance;
  }
};

struct MetricSpec {
  std::string name;  // "max_rope_force"; reported by name in summaries
  FunctionalSpec functional;
  std::string unit;
  std::string description;
};

struct Criteria {
  std::string objective_name = "objective";  // e.g. "Omega"
  FunctionalSpec objective;                  // minimised
  std::string objective_unit = "-";
  std::string objective_description;         // "dynamic overload factor of the hoist rope (eq. 17)"
  std::vector<ConstraintSpec> constraints;   // the optimisation problem's, in this order
  std::vector<MetricSpec> metrics;           // reported, not optimised
  std::vector<ConstraintSpec> checks;        // plausibility: a violated check invalidates the run
  double t_end = 0.0;                        // s, end of a simulation unless a run says otherwise

  // Appends a constraint (tolerance 0) / a metric.
  void AddConstraint(std::string name, FunctionalSpec functional, Bound bound, double limit,
                     std::string unit, double scale, double margin, std::string description);
  void AddMetric(std::string name, FunctionalSpec functional, std::string unit,
                 std::string description);
  // Appends the plausibility check "channel never negative over the whole run" (a rope never
  // pushes, a deck never pulls: tension-only models a physical run cannot break).
  void AddNeverNegativeCheck(std::string name, std::string channel, std::string unit,
                             std::string description);

  // Throws std::invalid_argument naming the functional, constraint or metric that refers to a
  // channel `outputs` lacks, or that has a bad value (scale <= 0, negative margin, duplicate name).
  void Validate(const ChannelTable& outputs) const;
};

// What a run's Criteria evaluated to. Names are copied from the Criteria.
struct ConstraintValue {
  std::string name;
  double value = kNaN;
  double limit = 0.0;
  bool upper = true;        // value <= limit (else >=)
  bool satisfied = false;
  std::string unit;
};
struct MetricValue {
  std::string name;
  double value = kNaN;
  double time = kNaN;       // s, where a max/min is reached or the time of a ValueAt
  std::string unit;
};

// Reads output values at a time inside the current step (from the integrator's dense output).
class OutputProbe {
 public:
  virtual ~OutputProbe() = default;
  // The output channels at time t of the current step; false when unavailable.
  virtual bool At(double t, const double** outputs) = 0;
};

class CriteriaEvaluator {
 public:
  // Binds the criteria to the channel table (throws std::invalid_argument as Criteria::Validate).
  CriteriaEvaluator(const Criteria& criteria, const ChannelTable& outputs);
  ~CriteriaEvaluator();
  CriteriaEvaluator(CriteriaEvaluator&&) noexcept;
  CriteriaEvaluator& operator=(CriteriaEvaluator&&) noexcept;

  void Reset();
  // One accepted step (and the initial state with step 0). `probe` may be null (no dense output).
  void Observe(const Sample& sample, OutputProbe* probe);

  double Objective() const;
  double ObjectiveTime() const;  // s, where the objective's max/min is reached (NaN if none)
  // From the next Reset on, every max, min and max_abs functional whose window, clipped to
  // [t_start, t_end], is finite also keeps its value over each of `bins` equal parts of that
  // window (0: none). The functional is the max (min) of its parts' values: an optimiser can
  // treat each part as a smooth term of a minimax ("slsqp", docs/optimisation.md).
  void SetParts(int bins, double t_start, double t_end);
  // The number of parts of the objective / of constraint i (0: it has none), and their values
  // after a run into `out` (of that size). A part without a sample (narrower than a step) takes
  // its neighbour's value.
  int ObjectiveParts() const { return PartCount(objective_); }
  void ObjectivePartValues(Eigen::Ref<Eigen::VectorXd> out) const { PartValues(objective_, out); }
  int ConstraintParts(int i) const { return PartCount(constraints_[static_cast<size_t>(i)]); }
  void ConstraintPartValues(int i, Eigen::Ref<Eigen::VectorXd> out) const {
    PartValues(constraints_[static_cast<size_t>(i)], out);
  }
  // Into vectors reused across runs (sized on first use).
  void Constraints(std::vector<ConstraintValue>* out) const;
  void Metrics(std::vector<MetricValue>* out) const;
  void Checks(std::vector<ConstraintValue>* out) const;
  const Criteria& criteria() const { return criteria_; }

 private:
  struct Accumulator;
  // A functional of the criteria: the accumulator computing it, and whether its value is the
  // absolute value of the accumulator's (AbsValueAt shares the ValueAt accumulator).
  struct Reference {
    int accumulator = -1;
    bool absolute = false;
  };
  Reference Compile(const FunctionalSpec& spec, const ChannelTable& outputs);
  double ValueOf(Reference r) const;
  double TimeOf(Reference r) const;
  int PartCount(Reference r) const;
  void PartValues(Reference r, Eigen::Ref<Eigen::VectorXd> out) const;
  void FillConstraints(const std::vector<ConstraintSpec>& specs,
                       const std::vector<Reference>& references,
                       std::vector<ConstraintValue>* out) const;

  Criteria criteria_;
  std::vector<Accumulator> accumulators_;
  std::vector<std::unique_ptr<CustomFunctional>> custom_;
  Reference objective_;
  std::vector<Reference> constraints_, metrics_, checks_;
};

}  // namespace rfekit::crane
