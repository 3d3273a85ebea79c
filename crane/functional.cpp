#include "crane/functional.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <set>
#include <sstream>
#include <stdexcept>

namespace rfekit::crane {
namespace {

// Times closer than this (relative, at least 1 s) count as equal when matching samples to window
// ends: RK4 steps end on t0 + k h up to round-off.
constexpr double kTimeTolerance = 1e-9;

std::string Number(double v) {
  std::ostringstream os;
  os.precision(6);
  os << v;
  return os.str();
}

}  // namespace

std::string TimeWindow::ToString() const {
  if (std::isinf(begin) && std::isinf(end)) return "the whole run";
  const std::string a = std::isinf(begin) ? "start" : Number(begin);
  const std::string b = std::isinf(end) ? "end" : Number(end);
  return "[" + a + ", " + b + (end_open ? ") s" : "] s");
}

const char* ToString(Statistic statistic) {
  switch (statistic) {
    case Statistic::kMax: return "max";
    case Statistic::kMin: return "min";
    case Statistic::kMaxAbs: return "max_abs";
    case Statistic::kValueAt: return "value_at";
    case Statistic::kAbsValueAt: return "abs_value_at";
    case Statistic::kRms: return "rms";
    case Statistic::kIntegral: return "integral";
    case Statistic::kCustom: return "custom";
  }
  return "?";
}

namespace {
FunctionalSpec Make(Statistic s, std::string channel, TimeWindow window) {
  FunctionalSpec f;
  f.statistic = s;
  f.channel = std::move(channel);
  f.window = window;
  return f;
}
}  // namespace

FunctionalSpec FunctionalSpec::MaxOver(std::string channel, TimeWindow window) {
  return Make(Statistic::kMax, std::move(channel), window);
}
FunctionalSpec FunctionalSpec::MinOver(std::string channel, TimeWindow window) {
  return Make(Statistic::kMin, std::move(channel), window);
}
FunctionalSpec FunctionalSpec::MaxAbsOver(std::string channel, TimeWindow window) {
  return Make(Statistic::kMaxAbs, std::move(channel), window);
}
FunctionalSpec FunctionalSpec::ValueAt(std::string channel, double t) {
  return Make(Statistic::kValueAt, std::move(channel), TimeWindow::Closed(t, t));
}
FunctionalSpec FunctionalSpec::AbsValueAt(std::string channel, double t) {
  return Make(Statistic::kAbsValueAt, std::move(channel), TimeWindow::Closed(t, t));
}
FunctionalSpec FunctionalSpec::RmsOver(std::string channel, TimeWindow window) {
  return Make(Statistic::kRms, std::move(channel), window);
}
FunctionalSpec FunctionalSpec::IntegralOver(std::string channel, TimeWindow window) {
  return Make(Statistic::kIntegral, std::move(channel), window);
}
FunctionalSpec FunctionalSpec::Custom(std::string description, CustomFunctionalFactory factory) {
  FunctionalSpec f;
  f.statistic = Statistic::kCustom;
  f.description = std::move(description);
  f.custom = std::move(factory);
  return f;
}

std::string FunctionalSpec::Describe() const {
  switch (statistic) {
    case Statistic::kMax: return "max of " + channel + " over " + window.ToString();
    case Statistic::kMin: return "min of " + channel + " over " + window.ToString();
    case Statistic::kMaxAbs: return "max of |" + channel + "| over " + window.ToString();
    case Statistic::kValueAt: return channel + " at t = " + Number(window.end) + " s";
    case Statistic::kAbsValueAt: return "|" + channel + "| at t = " + Number(window.end) + " s";
    case Statistic::kRms: return "RMS of " + channel + " over " + window.ToString();
    case Statistic::kIntegral: return "integral of " + channel + " over " + window.ToString();
    case Statistic::kCustom: return description;
  }
  return description;
}

std::string FunctionalSpec::ValueUnit(const std::string& unit) const {
  if (statistic != Statistic::kIntegral) return unit;
  return unit == "-" ? "s" : unit + " s";
}

void Criteria::AddConstraint(std::string name, FunctionalSpec functional, Bound bound,
                             double limit, std::string unit, double scale, double margin,
                             std::string description) {
  ConstraintSpec k;
  k.name = std::move(name);
  k.functional = std::move(functional);
  k.bound = bound;
  k.limit = limit;
  k.unit = std::move(unit);
  k.scale = scale;
  k.margin = margin;
  k.description = std::move(description);
  constraints.push_back(std::move(k));
}

void Criteria::AddMetric(std::string name, FunctionalSpec functional, std::string unit,
                         std::string description) {
  metrics.push_back({std::move(name), std::move(functional), std::move(unit), std::move(description)});
}

void Criteria::AddNeverNegativeCheck(std::string name, std::string channel, std::string unit,
                                     std::string description) {
  ConstraintSpec k;
  k.name = std::move(name);
  k.functional = FunctionalSpec::MinOver(std::move(channel));
  k.bound = Bound::kLower;
  k.limit = 0.0;
  k.unit = std::move(unit);
  k.description = std::move(description);
  checks.push_back(std::move(k));
}

void Criteria::Validate(const ChannelTable& outputs) const {
  const auto check_functional = [&](const FunctionalSpec& f, const std::string& what) {
    if (f.statistic == Statistic::kCustom) {
      if (!f.custom) throw std::invalid_argument(what + ": a custom functional needs a factory");
      return;
    }
    if (!outputs.Find(f.channel)) {
      std::string known;
      for (const Channel& c : outputs) known += (known.empty() ? "" : ", ") + c.name;
      throw std::invalid_argument(what + ": no output channel '" + f.channel +
                                  "' (channels: " + known + ")");
    }
    if (std::isnan(f.window.begin) || std::isnan(f.window.end) ||
        !(f.window.begin <= f.window.end)) {
      throw std::invalid_argument(what + ": the time window " + f.window.ToString() +
                                  " must have begin <= end");
    }
  };
  check_functional(objective, "objective");
  std::set<std::string> names;
  const auto check_constraint = [&](const ConstraintSpec& c, const std::string& what) {
    if (c.name.empty()) throw std::invalid_argument(what + ": a constraint needs a name");
    if (!names.insert(c.name).second) {
      throw std::invalid_argument(what + " '" + c.name + "' is defined twice");
    }
    check_functional(c.functional, what + " '" + c.name + "'");
    if (!std::isfinite(c.limit)) {
      throw std::invalid_argument(what + " '" + c.name + "': limit must be finite");
    }
    if (!(std::isfinite(c.scale) && c.scale > 0.0)) {
      throw std::invalid_argument(what + " '" + c.name + "': scale must be > 0, got " +
                                  Number(c.scale));
    }
    if (!(std::isfinite(c.tolerance) && c.tolerance >= 0.0)) {
      throw std::invalid_argument(what + " '" + c.name + "': tolerance must be >= 0, got " +
                                  Number(c.tolerance));
    }
    if (!(std::isfinite(c.margin) && c.margin >= 0.0)) {
      throw std::invalid_argument(what + " '" + c.name + "': margin must be >= 0, got " +
                                  Number(c.margin));
    }
  };
  for (const ConstraintSpec& c : constraints) check_constraint(c, "constraint");
  for (const ConstraintSpec& c : checks) check_constraint(c, "check");
  std::set<std::string> metric_names;
  for (const MetricSpec& m : metrics) {
    if (m.name.empty() || !metric_names.insert(m.name).second) {
      throw std::invalid_argument("metric '" + m.name + "': needs a unique, non-empty name");
    }
    check_functional(m.functional, "metric '" + m.name + "'");
  }
  if (!std::isfinite(t_end)) throw std::invalid_argument("criteria: t_end must be finite");
}

// ---------------------------------------------------------------------------------------------

struct CriteriaEvaluator::Accumulator {
  Statistic statistic = Statistic::kMax;  // kAbsValueAt is stored as kValueAt
  int channel = -1;                       // output index; custom: index into custom_
  TimeWindow window;
  // Running state.
  double value = kNaN;
  double time = kNaN;
  bool started = false;    // a sample inside the window was seen (max/min/rms/integral)
  bool captured = false;   // value_at: taken
  double last_t = 0.0, last_y = 0.0;  // rms/integral: previous sample in the window
  double sum = 0.0;                    // rms: integral of y^2; integral: integral of y
  double first_t = 0.0;
  // max/min/max_abs with parts (CriteriaEvaluator::SetParts): the value over each part of the
  // window [parts_begin, parts_begin + parts.size() parts_width].
  std::vector<double> parts;
  double parts_begin = 0.0, parts_width = 0.0;

  void Reset() {
    value = time = kNaN;
    started = captured = false;
    last_t = last_y = sum = first_t = 0.0;
    const double none = statistic == Statistic::kMin ? std::numeric_limits<double>::infinity()
                                                     : -std::numeric_limits<double>::infinity();
    std::fill(parts.begin(), parts.end(), none);
  }

  bool SameAs(const Accumulator& o) const {
    return statistic == o.statistic && statistic != Statistic::kCustom && channel == o.channel &&
           window.begin == o.window.begin && window.end == o.window.end &&
           window.end_open == o.window.end_open;
  }
};

CriteriaEvaluator::CriteriaEvaluator(const Criteria& criteria, const ChannelTable& outputs)
    : criteria_(criteria) {
  criteria_.Validate(outputs);
  objective_ = Compile(criteria_.objective, outputs);
  for (const ConstraintSpec& c : criteria_.constraints) {
    constraints_.push_back(Compile(c.functional, outputs));
  }
  for (const MetricSpec& m : criteria_.metrics) metrics_.push_back(Compile(m.functional, outputs));
  for (const ConstraintSpec& c : criteria_.checks) checks_.push_back(Compile(c.functional, outputs));
  Reset();
}

CriteriaEvaluator::~CriteriaEvaluator() = default;
CriteriaEvaluator::CriteriaEvaluator(CriteriaEvaluator&&) noexcept = default;
CriteriaEvaluator& CriteriaEvaluator::operator=(CriteriaEvaluator&&) noexcept = default;

CriteriaEvaluator::Reference CriteriaEvaluator::Compile(const FunctionalSpec& spec,
                                                        const ChannelTable& outputs) {
  Accumulator a;
  Reference r;
  a.window = spec.window;
  if (spec.statistic == Statistic::kCustom) {
    a.statistic = Statistic::kCustom;
    a.channel = static_cast<int>(custom_.size());
    custom_.push_back(spec.custom(outputs));
    if (!custom_.back()) throw std::logic_error("CriteriaEvaluator: a custom factory returned null");
  } else {
    a.channel = outputs.Index(spec.channel);
    a.statistic = spec.statistic == Statistic::kAbsValueAt ? Statistic::kValueAt : spec.statistic;
    r.absolute = spec.statistic == Statistic::kAbsValueAt;
    for (size_t i = 0; i < accumulators_.size(); ++i) {
      if (accumulators_[i].SameAs(a)) {
        r.accumulator = static_cast<int>(i);
        return r;
      }
    }
  }
  accumulators_.push_back(a);
  r.accumulator = static_cast<int>(accumulators_.size()) - 1;
  return r;
}

void CriteriaEvaluator::Reset() {
  for (Accumulator& a : accumulators_) a.Reset();
  for (auto& c : custom_) c->Reset();
}

void CriteriaEvaluator::SetParts(int bins, double t_start, double t_end) {
  for (Accumulator& a : accumulators_) {
    a.parts.clear();
    if (bins <= 0 || (a.statistic != Statistic::kMax && a.statistic != Statistic::kMin &&
                      a.statistic != Statistic::kMaxAbs)) {
      continue;
    }
    const double begin = std::max(a.window.begin, t_start);
    const double end = std::min(a.window.end, t_end);
    if (!(std::isfinite(begin) && std::isfinite(end) && end > begin)) continue;
    a.parts_begin = begin;
    a.parts_width = (end - begin) / bins;
    a.parts.assign(static_cast<size_t>(bins), 0.0);
    a.Reset();
  }
}

int CriteriaEvaluator::PartCount(Reference r) const {
  if (r.absolute) return 0;
  return static_cast<int>(accumulators_[static_cast<size_t>(r.accumulator)].parts.size());
}

void CriteriaEvaluator::PartValues(Reference r, Eigen::Ref<Eigen::VectorXd> out) const {
  const auto k = static_cast<Eigen::Index>(PartCount(r));
  if (out.size() != k) throw std::logic_error("CriteriaEvaluator::PartValues: wrong size");
  const std::vector<double>& parts = accumulators_[static_cast<size_t>(r.accumulator)].parts;
  for (Eigen::Index i = 0; i < k; ++i) out[i] = parts[static_cast<size_t>(i)];
  // Parts without a sample (still +-inf): the previous part's value, leading ones the next's.
  for (Eigen::Index i = 1; i < k; ++i) {
    if (std::isinf(out[i])) out[i] = out[i - 1];
  }
  for (Eigen::Index i = k - 2; i >= 0; --i) {
    if (std::isinf(out[i])) out[i] = out[i + 1];
  }
}

void CriteriaEvaluator::Observe(const Sample& s, OutputProbe* probe) {
  const double t = s.t;
  const double eps = kTimeTolerance * std::max(1.0, std::abs(t));
  for (Accumulator& a : accumulators_) {
    switch (a.statistic) {
      case Statistic::kCustom:
        custom_[static_cast<size_t>(a.channel)]->Observe(s);
        break;
      case Statistic::kValueAt: {
        const double at = a.window.end;
        if (a.captured || t < at - eps) break;
        a.captured = true;
        a.time = at;
        a.value = s.outputs[a.channel];
        // The step ends after `at`: read the state at `at` from the step's interpolant.
        const double* y = nullptr;
        if (probe != nullptr && s.step > 0 && t > at + eps && probe->At(at, &y)) {
          a.value = y[a.channel];
        }
        break;
      }
      case Statistic::kMax:
      case Statistic::kMin:
      case Statistic::kMaxAbs: {
        if (!a.window.Contains(t, eps)) break;
        double y = s.outputs[a.channel];
        if (a.statistic == Statistic::kMaxAbs) y = std::abs(y);
        const bool min = a.statistic == Statistic::kMin;
        const bool better = min ? y < a.value : y > a.value;
        if (!a.started || better) {
          a.value = y;
          a.time = t;
        }
        a.started = true;
        if (!a.parts.empty()) {
          const double part = std::floor((t - a.parts_begin) / a.parts_width);
          const auto last = static_cast<double>(a.parts.size() - 1);
          double& p = a.parts[static_cast<size_t>(std::clamp(part, 0.0, last))];
          p = min ? std::min(p, y) : std::max(p, y);
        }
        break;
      }
      case Statistic::kRms:
      case Statistic::kIntegral: {
        if (!a.window.Contains(t, eps)) break;
        const double y = s.outputs[a.channel];
        if (a.started) {
          const double dt = t - a.last_t;
          a.sum += a.statistic == Statistic::kRms ? 0.5 * dt * (a.last_y * a.last_y + y * y)
                                                  : 0.5 * dt * (a.last_y + y);
        } else {
          a.first_t = t;
        }
        a.started = true;
        a.last_t = t;
        a.last_y = y;
        if (a.statistic == Statistic::kIntegral) {
          a.value = a.sum;
        } else {
          const double span = t - a.first_t;
          a.value = span > 0.0 ? std::sqrt(a.sum / span) : std::abs(y);
        }
        break;
      }
      case Statistic::kAbsValueAt:  // stored as kValueAt
        break;
    }
  }
}

double CriteriaEvaluator::ValueOf(Reference r) const {
  const Accumulator& a = accumulators_[static_cast<size_t>(r.accumulator)];
  const double v =
      a.statistic == Statistic::kCustom ? custom_[static_cast<size_t>(a.channel)]->Value() : a.value;
  return r.absolute ? std::abs(v) : v;
}

double CriteriaEvaluator::TimeOf(Reference r) const {
  const Accumulator& a = accumulators_[static_cast<size_t>(r.accumulator)];
  return a.statistic == Statistic::kCustom ? custom_[static_cast<size_t>(a.channel)]->Time() : a.time;
}

double CriteriaEvaluator::Objective() const { return ValueOf(objective_); }
double CriteriaEvaluator::ObjectiveTime() const { return TimeOf(objective_); }

void CriteriaEvaluator::FillConstraints(const std::vector<ConstraintSpec>& specs,
                                        const std::vector<Reference>& references,
                                        std::vector<ConstraintValue>* out) const {
  out->resize(specs.size());
  for (size_t i = 0; i < specs.size(); ++i) {
    const ConstraintSpec& c = specs[i];
    ConstraintValue& v = (*out)[i];
    v.name = c.name;
    v.value = ValueOf(references[i]);
    v.limit = c.limit;
    v.upper = c.bound == Bound::kUpper;
    v.satisfied = c.Satisfied(v.value);
    v.unit = c.unit;
  }
}

void CriteriaEvaluator::Constraints(std::vector<ConstraintValue>* out) const {
  FillConstraints(criteria_.constraints, constraints_, out);
}

void CriteriaEvaluator::Checks(std::vector<ConstraintValue>* out) const {
  FillConstraints(criteria_.checks, checks_, out);
}

void CriteriaEvaluator::Metrics(std::vector<MetricValue>* out) const {
  out->resize(criteria_.metrics.size());
  for (size_t i = 0; i < criteria_.metrics.size(); ++i) {
    MetricValue& v = (*out)[i];
    v.name = criteria_.metrics[i].name;
    v.value = ValueOf(metrics_[i]);
    v.time = TimeOf(metrics_[i]);
    v.unit = criteria_.metrics[i].unit;
  }
}

}  // namespace rfekit::crane
