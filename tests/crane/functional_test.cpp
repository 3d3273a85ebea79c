// The functional and constraint library (crane/functional.h) on synthetic samples whose
// statistics are known in closed form, the channel tables, and the model-file overrides of a
// kind's criteria (crane/crane_definition.h).

#include <cmath>
#include <memory>
#include <numbers>
#include <vector>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "crane/channel.h"
#include "crane/crane_definition.h"
#include "crane/functional.h"

namespace rfekit::crane {
namespace {

using ::testing::HasSubstr;

const ChannelTable& TwoChannels() {
  static const ChannelTable table{{"a", "m", "a test channel", true}, {"b", "N", "another"}};
  return table;
}

// Feeds y_a = f(t), y_b = g(t) at t = 0, h, 2h, ..., t_end (steps numbered from 0).
template <class F, class G>
void Feed(CriteriaEvaluator* e, F f, G g, double h, double t_end, OutputProbe* probe = nullptr) {
  e->Reset();
  const int n = static_cast<int>(std::lround(t_end / h));
  for (int k = 0; k <= n; ++k) {
    const double t = k * h;
    const double y[2] = {f(t), g(t)};
    e->Observe(Sample{t, y, k}, probe);
  }
}

Criteria WithObjective(FunctionalSpec f) {
  Criteria c;
  c.objective = std::move(f);
  c.t_end = 10.0;
  return c;
}

// y = sin t on [0, 2 pi] sampled every 1 ms: max 1 at pi/2, min -1 at 3 pi/2; over the half-open
// window [0, pi/2) the max is the last sample before pi/2 (sin(pi/2 - h) = 1 - h^2/2).
TEST(Functional, MaxMinAndWindowsOnASine) {
  const double h = 1e-3;
  const auto sine = [](double t) { return std::sin(t); };
  const auto zero = [](double) { return 0.0; };
  {
    CriteriaEvaluator e(WithObjective(FunctionalSpec::MaxOver("a")), TwoChannels());
    Feed(&e, sine, zero, h, 2 * std::numbers::pi);
    EXPECT_NEAR(e.Objective(), 1.0, h * h);           // sampling: 1 - cos(h/2) <= h^2/8
    EXPECT_NEAR(e.ObjectiveTime(), std::numbers::pi / 2, h);
  }
  {
    CriteriaEvaluator e(WithObjective(FunctionalSpec::MinOver("a")), TwoChannels());
    Feed(&e, sine, zero, h, 2 * std::numbers::pi);
    EXPECT_NEAR(e.Objective(), -1.0, h * h);
    EXPECT_NEAR(e.ObjectiveTime(), 1.5 * std::numbers::pi, h);
  }
  {
    // [0, 1.0): the samples stop before t = 1 (1 - 1e-9 relative counts as 1: excluded).
    CriteriaEvaluator e(WithObjective(FunctionalSpec::MaxOver("a", TimeWindow::HalfOpen(0.0, 1.0))),
                        TwoChannels());
    Feed(&e, sine, zero, h, 2.0);
    EXPECT_DOUBLE_EQ(e.Objective(), std::sin(0.999));
    CriteriaEvaluator closed(WithObjective(FunctionalSpec::MaxOver("a", TimeWindow::Closed(0.0, 1.0))),
                             TwoChannels());
    Feed(&closed, sine, zero, h, 2.0);
    EXPECT_DOUBLE_EQ(closed.Objective(), std::sin(1.0));
  }
  {
    CriteriaEvaluator e(WithObjective(FunctionalSpec::MaxAbsOver("a", TimeWindow::Closed(3.5, 5.0))),
                        TwoChannels());
    Feed(&e, sine, zero, h, 2 * std::numbers::pi);
    EXPECT_NEAR(e.Objective(), 1.0, h * h);  // |sin| peaks at 3 pi/2 = 4.71 inside the window
  }
}

// The trapezoidal integral of y = t^2 on [0, 1] with step h is 1/3 + h^2/6 exactly; RMS =
// sqrt(integral of y^2 / 1) with y^2 = t^4: 1/5 + h^2/3 + O(h^4) under the trapezoid rule.
TEST(Functional, IntegralAndRmsFollowTheTrapezoidRule) {
  const double h = 1e-2;
  const auto square = [](double t) { return t * t; };
  const auto zero = [](double) { return 0.0; };
  CriteriaEvaluator integral(WithObjective(FunctionalSpec::IntegralOver("a", TimeWindow::Closed(0.0, 1.0))),
                             TwoChannels());
  Feed(&integral, square, zero, h, 2.0);
  EXPECT_NEAR(integral.Objective(), 1.0 / 3.0 + h * h / 6.0, 1e-14);
  CriteriaEvaluator rms(WithObjective(FunctionalSpec::RmsOver("a", TimeWindow::Closed(0.0, 1.0))),
                        TwoChannels());
  Feed(&rms, square, zero, h, 2.0);
  EXPECT_NEAR(rms.Objective(), std::sqrt(0.2 + h * h / 3.0), 1e-7);  // O(h^4) = 1e-8
}

// A step that ends after the ValueAt time reads the value there from the probe (the integrator's
// dense output); AbsValueAt shares the accumulator and takes the absolute value.
TEST(Functional, ValueAtReadsInsideTheStep) {
  struct Linear final : OutputProbe {
    double y[2] = {0, 0};
    bool At(double t, const double** out) override {
      y[0] = -3.0 * t;  // the same function as the samples, at any t
      y[1] = 0.0;
      *out = y;
      return true;
    }
  } probe;
  Criteria c = WithObjective(FunctionalSpec::ValueAt("a", 0.25));
  ConstraintSpec k;
  k.name = "abs_a_at_quarter";
  k.functional = FunctionalSpec::AbsValueAt("a", 0.25);
  k.bound = Bound::kUpper;
  k.limit = 0.7;
  c.constraints.push_back(k);
  CriteriaEvaluator e(c, TwoChannels());
  Feed(&e, [](double t) { return -3.0 * t; }, [](double) { return 0.0; }, 0.1, 1.0, &probe);
  EXPECT_DOUBLE_EQ(e.Objective(), -0.75);  // t = 0.25 lies inside the step (0.2, 0.3]
  std::vector<ConstraintValue> values;
  e.Constraints(&values);
  ASSERT_EQ(values.size(), 1u);
  EXPECT_DOUBLE_EQ(values[0].value, 0.75);
  EXPECT_FALSE(values[0].satisfied);  // 0.75 > 0.7
  // Without a probe the step's own state is taken (the first sample at or after t).
  CriteriaEvaluator plain(c, TwoChannels());
  Feed(&plain, [](double t) { return -3.0 * t; }, [](double) { return 0.0; }, 0.1, 1.0);
  EXPECT_NEAR(plain.Objective(), -0.9, 1e-12);
}

TEST(Functional, ConstraintsMetricsChecksAndCustomFunctionals) {
  // A custom functional: the first time b exceeds 5.
  class FirstAbove final : public CustomFunctional {
   public:
    void Reset() override { t_ = kNaN; }
    void Observe(const Sample& s) override {
      if (std::isnan(t_) && s.outputs[1] > 5.0) t_ = s.t;
    }
    double Value() const override { return t_; }

   private:
    double t_ = kNaN;
  };
  Criteria c = WithObjective(FunctionalSpec::MaxOver("a"));
  ConstraintSpec upper;
  upper.name = "b_max";
  upper.functional = FunctionalSpec::MaxOver("b");
  upper.limit = 10.0;
  upper.tolerance = 0.5;
  c.constraints.push_back(upper);
  ConstraintSpec lower = upper;
  lower.name = "b_min";
  lower.functional = FunctionalSpec::MinOver("b");
  lower.bound = Bound::kLower;
  lower.limit = 0.5;
  lower.tolerance = 0.25;
  c.constraints.push_back(lower);
  c.metrics.push_back({"crossing", FunctionalSpec::Custom("first b > 5", [](const ChannelTable&) {
                         return std::make_unique<FirstAbove>();
                       }), "s", ""});
  c.metrics.push_back({"a_max", FunctionalSpec::MaxOver("a"), "m", ""});  // shares the objective's
  CriteriaEvaluator e(c, TwoChannels());
  Feed(&e, [](double t) { return t; }, [](double t) { return 10.25 * t; }, 0.125, 1.0);
  std::vector<ConstraintValue> constraints;
  e.Constraints(&constraints);
  ASSERT_EQ(constraints.size(), 2u);
  EXPECT_EQ(constraints[0].name, "b_max");
  EXPECT_DOUBLE_EQ(constraints[0].value, 10.25);
  EXPECT_TRUE(constraints[0].satisfied);   // within limit + tolerance
  EXPECT_DOUBLE_EQ(constraints[1].value, 0.0);
  EXPECT_FALSE(constraints[1].satisfied);  // 0 < limit - tolerance = 0.25
  std::vector<MetricValue> metrics;
  e.Metrics(&metrics);
  ASSERT_EQ(metrics.size(), 2u);
  EXPECT_DOUBLE_EQ(metrics[0].value, 0.5);  // 10.25 * 0.5 = 5.125 > 5 first at t = 0.5
  EXPECT_DOUBLE_EQ(metrics[1].value, 1.0);
}

TEST(Functional, CriteriaValidationNamesWhatIsWrong) {
  Criteria c = WithObjective(FunctionalSpec::MaxOver("nope"));
  try {
    c.Validate(TwoChannels());
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_THAT(e.what(), HasSubstr("objective: no output channel 'nope' (channels: a, b)"));
  }
  c.objective = FunctionalSpec::MaxOver("a");
  ConstraintSpec k;
  k.name = "k";
  k.functional = FunctionalSpec::MaxOver("a");
  k.scale = 0.0;
  c.constraints.push_back(k);
  EXPECT_THROW(c.Validate(TwoChannels()), std::invalid_argument);
  c.constraints[0].scale = 1.0;
  c.constraints.push_back(c.constraints[0]);
  try {
    c.Validate(TwoChannels());
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_THAT(e.what(), HasSubstr("'k' is defined twice"));
  }
}

TEST(ChannelTable, FindIndexAndTrajectoryColumns) {
  const ChannelTable& t = TwoChannels();
  EXPECT_EQ(t.size(), 2);
  EXPECT_EQ(t.Index("b"), 1);
  EXPECT_FALSE(t.Find("c").has_value());
  EXPECT_EQ(t.TrajectoryIndices(), std::vector<int>{0});
  // A missing name fixed in code and a duplicate declaration are programming errors.
  EXPECT_THROW((void)t.Index("c"), std::logic_error);
  ChannelTable u;
  u.Add({"x", "m", ""});
  EXPECT_THROW(u.Add({"x", "m", ""}), std::logic_error);
}

TEST(CriteriaOverrides, ChangeRemoveAndAddConstraints) {
  Criteria c = WithObjective(FunctionalSpec::MaxOver("a"));
  ConstraintSpec k;
  k.name = "b_max";
  k.functional = FunctionalSpec::MaxOver("b");
  k.limit = 10.0;
  k.scale = 0.5;
  k.margin = 0.1;
  c.constraints.push_back(k);
  k.name = "a_end";
  k.functional = FunctionalSpec::ValueAt("a", 1.0);
  c.constraints.push_back(k);

  CriteriaOverrides o;
  o.objective = FunctionalSpec::RmsOver("b");
  ConstraintOverride change;
  change.name = "b_max";
  change.limit = 12.0;  // only the limit changes: scale and margin stay the kind's
  o.constraints.push_back(change);
  ConstraintOverride remove;
  remove.name = "a_end";
  remove.remove = true;
  o.constraints.push_back(remove);
  ConstraintOverride add;
  add.name = "a_min";
  add.functional = FunctionalSpec::MinOver("a");
  add.bound = Bound::kLower;
  add.limit = -4.0;
  o.constraints.push_back(add);
  o.ApplyTo(&c, TwoChannels());

  EXPECT_EQ(c.objective.statistic, Statistic::kRms);
  ASSERT_EQ(c.constraints.size(), 2u);
  EXPECT_EQ(c.constraints[0].name, "b_max");
  EXPECT_EQ(c.constraints[0].limit, 12.0);
  EXPECT_EQ(c.constraints[0].scale, 0.5);
  EXPECT_EQ(c.constraints[0].margin, 0.1);
  EXPECT_EQ(c.constraints[1].name, "a_min");
  EXPECT_EQ(c.constraints[1].unit, "m");                // from the channel
  EXPECT_DOUBLE_EQ(c.constraints[1].scale, 0.05 * 4.0);  // 5 % of |limit| for a new constraint
  EXPECT_NO_THROW(c.Validate(TwoChannels()));

  ConstraintOverride incomplete;
  incomplete.name = "new";
  incomplete.limit = 1.0;
  CriteriaOverrides bad;
  bad.constraints.push_back(incomplete);
  EXPECT_THROW(bad.ApplyTo(&c, TwoChannels()), std::invalid_argument);
}

}  // namespace
}  // namespace rfekit::crane
