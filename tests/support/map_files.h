#pragma once
// Comparing the node datasets of two map files bit for bit (the numbers of a map never depend on
// threads, ranks or interruptions; only /timing does).

#include <gtest/gtest.h>

#include <cstring>
#include <string>

#include "tools/io/map_file.h"

namespace rfekit::testing {

inline bool SameBits(double a, double b) { return std::memcmp(&a, &b, sizeof(double)) == 0; }

inline ::testing::AssertionResult SameBits(const Eigen::VectorXd& a, const Eigen::VectorXd& b) {
  if (a.size() != b.size()) return ::testing::AssertionFailure() << "sizes " << a.size() << " and " << b.size();
  for (Eigen::Index i = 0; i < a.size(); ++i) {
    if (!SameBits(a[i], b[i])) {
      return ::testing::AssertionFailure() << "entry " << i << ": " << a[i] << " against " << b[i];
    }
  }
  return ::testing::AssertionSuccess();
}

// Every dataset under /nodes, the axes, the layout and the settings hash equal.
inline void ExpectSameMap(const io::MapContents& a, const io::MapContents& b) {
  ASSERT_EQ(a.nodes.size(), b.nodes.size());
  EXPECT_EQ(a.settings_hash, b.settings_hash);
  EXPECT_EQ(a.model_hash, b.model_hash);
  EXPECT_EQ(a.options, b.options);
  ASSERT_EQ(a.grid.axes.size(), b.grid.axes.size());
  for (size_t i = 0; i < a.grid.axes.size(); ++i) {
    EXPECT_EQ(a.grid.axes[i].key, b.grid.axes[i].key);
    EXPECT_EQ(a.grid.axes[i].values, b.grid.axes[i].values);
  }
  EXPECT_EQ(a.layout.time, b.layout.time);
  EXPECT_EQ(a.layout.constraint_names, b.layout.constraint_names);
  for (size_t n = 0; n < a.nodes.size(); ++n) {
    const auto& x = a.nodes[n];
    const auto& y = b.nodes[n];
    SCOPED_TRACE("node " + std::to_string(n));
    EXPECT_EQ(x.node, y.node);
    EXPECT_EQ(x.ok, y.ok);
    EXPECT_EQ(x.message, y.message);
    EXPECT_TRUE(SameBits(x.decision, y.decision));
    EXPECT_TRUE(SameBits(x.objective_initial, y.objective_initial));
    EXPECT_TRUE(SameBits(x.objective_optimal, y.objective_optimal));
    EXPECT_EQ(x.feasible, y.feasible);
    EXPECT_TRUE(SameBits(x.constraint_values, y.constraint_values));
    EXPECT_TRUE(SameBits(x.constraint_limits, y.constraint_limits));
    EXPECT_EQ(x.constraint_satisfied, y.constraint_satisfied);
    EXPECT_EQ(x.evaluations, y.evaluations);
    EXPECT_EQ(x.verified, y.verified);
    EXPECT_TRUE(SameBits(x.verification_objective, y.verification_objective));
    EXPECT_TRUE(SameBits(x.relative_difference, y.relative_difference));
    EXPECT_EQ(x.verification_feasible, y.verification_feasible);
  }
}

}  // namespace rfekit::testing
