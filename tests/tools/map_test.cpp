// Maps of base functions, the library side (tools/study/map.h, tools/io/map_file.h): the grid's
// node numbering, the multilinear stencil (exact for data linear in each axis, periodic phase
// axes, points outside the grid), the HDF5 file written and read back, the node store.
#include <unistd.h>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>
#include <random>

#include "tests/support/map_files.h"
#include "tools/io/input_error.h"
#include "tools/io/map_file.h"
#include "tools/io/output.h"
#include "tools/io/plot.h"
#include "tools/study/map.h"

namespace rfekit::study {
namespace {

using ::testing::HasSubstr;

// Interpolation of data linear in each axis reproduces it up to round-off of a few products.
constexpr double kRoundOff = 1e-12;

MapGrid TwoAxes() {
  return MapGrid{{MakeMapAxis("load.mass", {5000.0, 8000.0, 12000.0}),
                  MakeMapAxis("deck.heave_amplitude", {0.0, 0.5, 2.0})}};
}

TEST(MapGrid, NodesAreRowMajorWithTheLastAxisFastest) {
  const MapGrid g = TwoAxes();
  ASSERT_EQ(g.NodeCount(), 9);
  EXPECT_EQ(g.Index(0), (std::vector<int>{0, 0}));
  EXPECT_EQ(g.Index(1), (std::vector<int>{0, 1}));
  EXPECT_EQ(g.Index(3), (std::vector<int>{1, 0}));
  EXPECT_EQ(g.Point(5), (std::vector<double>{8000.0, 2.0}));
  for (std::int64_t n = 0; n < g.NodeCount(); ++n) EXPECT_EQ(g.NodeOf(g.Index(n)), n);
}

TEST(MapGrid, RanksPartitionTheNodes) {
  std::vector<int> seen(11, 0);
  for (int r = 0; r < 3; ++r) {
    for (const auto n : NodesOfRank(11, r, 3)) {
      EXPECT_EQ(n % 3, r);
      ++seen[n];
    }
  }
  for (const int s : seen) EXPECT_EQ(s, 1);
}

TEST(MapGrid, InvalidGridsNameTheAxis) {
  std::string error;
  EXPECT_FALSE((MapGrid{{MakeMapAxis("load.mass", {2.0, 1.0})}}).IsValid(&error));
  EXPECT_THAT(error, HasSubstr("load.mass"));
  EXPECT_THAT(error, HasSubstr("strictly increasing"));
  EXPECT_FALSE((MapGrid{{MakeMapAxis("load.mass", {1.0}), MakeMapAxis("load.mass", {2.0})}}).IsValid(&error));
  EXPECT_THAT(error, HasSubstr("twice"));
  EXPECT_FALSE((MapGrid{{MakeMapAxis("deck.heave_phase", {0.0, 360.0})}}).IsValid(&error));
  EXPECT_THAT(error, HasSubstr("deck.heave_phase is periodic"));
  EXPECT_FALSE(MapGrid{}.IsValid(&error));
}

TEST(MapAxis, PhaseKeysArePeriodicInDegrees) {
  EXPECT_TRUE(MakeMapAxis("deck.heave_phase", {0.0}).periodic);
  EXPECT_EQ(MakeMapAxis("vessel.pitch_phase", {0.0}).period, 360.0);
  EXPECT_FALSE(MakeMapAxis("deck.heave_frequency", {0.0}).periodic);
}

TEST(MapStencil, AtANodeItIsThatNodeAlone) {
  const MapGrid g = TwoAxes();
  for (std::int64_t n = 0; n < g.NodeCount(); ++n) {
    const MapStencil s = Stencil(g, g.Point(n));
    ASSERT_EQ(s.nodes.size(), 1u);
    EXPECT_EQ(s.nodes[0], n);
    EXPECT_EQ(s.weights[0], 1.0);
  }
  Eigen::MatrixXd rows = Eigen::MatrixXd::Random(9, 4);
  const Eigen::VectorXd x = Interpolate(Stencil(g, {8000.0, 0.5}), rows);
  EXPECT_TRUE(testing::SameBits(x, Eigen::VectorXd(rows.row(4).transpose())));
}

TEST(MapStencil, InterpolationIsExactForDataLinearInEachAxis) {
  const MapGrid g = TwoAxes();
  // d(m, a) = c0 + c1 m + c2 a + c3 m a: linear in each axis, so multilinear interpolation
  // reproduces it everywhere in the grid (not just at the nodes).
  const auto data = [](double m, double a) {
    return Eigen::Vector2d(0.3 + 1e-4 * m - 0.7 * a + 2e-5 * m * a, -1.0 + 3e-4 * m + 0.1 * a);
  };
  Eigen::MatrixXd rows(g.NodeCount(), 2);
  for (std::int64_t n = 0; n < g.NodeCount(); ++n) {
    const auto p = g.Point(n);
    rows.row(n) = data(p[0], p[1]).transpose();
  }
  std::mt19937 random(7);
  std::uniform_real_distribution<double> mass(5000.0, 12000.0), amplitude(0.0, 2.0);
  for (int k = 0; k < 50; ++k) {
    const double m = mass(random), a = amplitude(random);
    const Eigen::VectorXd x = Interpolate(Stencil(g, {m, a}), rows);
    const Eigen::Vector2d expected = data(m, a);
    EXPECT_NEAR(x[0], expected[0], kRoundOff * (1.0 + std::abs(expected[0]))) << m << ", " << a;
    EXPECT_NEAR(x[1], expected[1], kRoundOff * (1.0 + std::abs(expected[1])));
  }
}

TEST(MapStencil, PhaseAxesWrapAroundThePeriod) {
  const MapGrid g{{MakeMapAxis("deck.heave_phase", {0.0, 90.0, 180.0, 270.0})}};
  // Between 270 and 360 (= 0): the last and the first node.
  MapStencil s = Stencil(g, {315.0});
  ASSERT_EQ(s.nodes.size(), 2u);
  EXPECT_EQ(s.nodes[0], 3);
  EXPECT_EQ(s.nodes[1], 0);
  EXPECT_DOUBLE_EQ(s.weights[0], 0.5);
  EXPECT_DOUBLE_EQ(s.weights[1], 0.5);
  // One period on or back is the same point.
  for (const double shift : {-720.0, -360.0, 360.0, 1080.0}) {
    const MapStencil t = Stencil(g, {45.0 + shift});
    ASSERT_EQ(t.nodes.size(), 2u) << shift;
    EXPECT_EQ(t.nodes, (std::vector<std::int64_t>{0, 1}));
    EXPECT_NEAR(t.weights[0], 0.5, kRoundOff);
    EXPECT_NEAR(t.point[0], 45.0, kRoundOff);
  }
  const MapStencil u = Stencil(g, {-90.0});
  ASSERT_EQ(u.nodes.size(), 1u);
  EXPECT_EQ(u.nodes[0], 3);
  // A phase grid that leaves a gap before the period closes still wraps through the gap.
  const MapGrid h{{MakeMapAxis("deck.heave_phase", {60.0, 120.0})}};
  const MapStencil v = Stencil(h, {0.0});  // 360: between 120 and 420 = 60 + 360
  ASSERT_EQ(v.nodes.size(), 2u);
  EXPECT_NEAR(v.weights[0], 60.0 / 300.0, kRoundOff);   // node 1 (120)
  EXPECT_NEAR(v.weights[1], 240.0 / 300.0, kRoundOff);  // node 0 (60)
}

TEST(MapStencil, OutsideTheGridNamesTheAxisAndItsRange) {
  const MapGrid g = TwoAxes();
  try {
    Stencil(g, {13000.0, 1.0});
    FAIL() << "no error";
  } catch (const std::out_of_range& e) {
    EXPECT_THAT(e.what(), HasSubstr("load.mass"));
    EXPECT_THAT(e.what(), HasSubstr("[5000, 12000]"));
  }
  try {
    Stencil(g, {6000.0, -0.1});
    FAIL() << "no error";
  } catch (const std::out_of_range& e) {
    EXPECT_THAT(e.what(), HasSubstr("deck.heave_amplitude"));
    EXPECT_THAT(e.what(), HasSubstr("[0, 2]"));
  }
  EXPECT_THROW(Stencil(g, {6000.0}), std::invalid_argument);
}

TEST(MapHash, IsFnv1aOfTheText) {
  // The published FNV-1a 64-bit test vectors.
  EXPECT_EQ(HashText(""), "cbf29ce484222325");
  EXPECT_EQ(HashText("a"), "af63dc4c8601ec8c");
}

// A map whose numbers are made up here (file format only, no optimisation).
io::MapContents SmallContents() {
  io::MapContents c;
  c.grid = MapGrid{{MakeMapAxis("load.mass", {1.0, 2.0}), MakeMapAxis("deck.heave_phase", {0.0, 90.0, 180.0})}};
  c.layout.kind = "onshore";
  c.layout.variant = "torque";
  c.layout.channel_names = {"torque"};
  c.layout.channel_units = {"m_N g r_b"};
  c.layout.channel_of = {0, 0, 0};
  c.layout.time = {0.0, 1.5, 3.0};
  c.layout.constraint_names = {"final_height", "max_torque"};
  c.layout.constraint_units = {"m", "N m"};
  c.layout.objective_name = "Omega";
  c.verified = true;
  c.rfekit_version = "test";
  c.created = "2026-01-01T00:00:00Z";
  c.model_source = "made up";
  c.model_text = "[load]\nmass = 1.0  # ünïcode\n";
  c.model_hash = HashText(c.model_text);
  c.options = {{"boom", "rigid"}};
  c.settings_hash = "0123456789abcdef";
  for (std::int64_t n = 0; n < c.grid.NodeCount(); ++n) {
    MapNodeResult r;
    r.node = n;
    r.ok = n != 4;
    r.message = r.ok ? "ok" : "diverged";
    r.decision = Eigen::Vector3d(0.1 * n, 1.0 / 3.0 + n, std::nextafter(1.0, 2.0));
    if (!r.ok) r.decision[1] = std::numeric_limits<double>::quiet_NaN();
    r.objective_initial = 2.0 + n;
    r.objective_optimal = 1.0 + 1e-17 * n + n / 7.0;
    r.feasible = n % 2 == 0;
    r.constraint_values = Eigen::Vector2d(-0.5 * n, 1e4 + n);
    r.constraint_limits = Eigen::Vector2d(0.0, 7e4);
    r.constraint_satisfied = {1, static_cast<char>(n % 2)};
    r.evaluations = 30 + static_cast<int>(n);
    r.verified = true;
    r.verification_objective = r.objective_optimal * 1.01;
    r.relative_difference = 0.01;
    r.verification_feasible = n % 3 == 0;
    r.wall_seconds = 0.25;
    c.nodes.push_back(r);
  }
  return c;
}

TEST(MapFile, WritesAndReadsBackEveryNumber) {
  const auto dir = std::filesystem::temp_directory_path() / ("rfekit_map_file_test_" + std::to_string(::getpid()));
  std::filesystem::remove_all(dir);
  const io::MapContents c = SmallContents();
  io::WriteMapFile(dir / "m.h5", c);
  for (const auto& e : std::filesystem::directory_iterator(dir)) {
    EXPECT_EQ(e.path().filename(), "m.h5") << "a temporary was left behind";
  }
  const io::MapContents r = io::ReadMapFile(dir / "m.h5");
  testing::ExpectSameMap(c, r);
  EXPECT_EQ(r.model_text, c.model_text);
  EXPECT_EQ(r.layout.channel_units, c.layout.channel_units);
  EXPECT_EQ(r.layout.kind, "onshore");
  EXPECT_TRUE(r.grid.axes[1].periodic);
  EXPECT_EQ(r.nodes[4].message, "diverged");
  EXPECT_TRUE(std::isnan(r.nodes[4].decision[1]));
  std::filesystem::remove_all(dir);
}

TEST(MapFile, ReadingSomethingElseNamesTheFile) {
  const auto dir = std::filesystem::temp_directory_path() / ("rfekit_map_file_bad_" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  {
    std::ofstream(dir / "not.h5") << "not an HDF5 file\n";
  }
  try {
    io::ReadMapFile(dir / "not.h5");
    FAIL() << "no error";
  } catch (const io::InputError& e) {
    EXPECT_THAT(e.what(), HasSubstr("not.h5"));
    EXPECT_THAT(e.what(), HasSubstr("not HDF5"));
  }
  EXPECT_THROW(io::ReadMapFile(dir / "missing.h5"), io::InputError);
  std::filesystem::remove_all(dir);
}

TEST(MapNodeStore, KeepsNodesAndRefusesOtherSettings) {
  const auto dir = std::filesystem::temp_directory_path() / ("rfekit_map_store_test_" + std::to_string(::getpid())) / "m.h5.nodes";
  std::filesystem::remove_all(dir.parent_path());
  const io::MapContents c = SmallContents();
  io::PrepareNodeStore(dir, "aaaa", {{"axes", "x"}}, /*resume=*/false);
  io::WriteNodeFile(dir, "aaaa", c.nodes[2], c.layout);
  io::WriteNodeFile(dir, "aaaa", c.nodes[4], c.layout);
  io::PrepareNodeStore(dir, "aaaa", {}, /*resume=*/true);  // same settings: kept
  std::map<std::int64_t, MapDecisionLayout> layouts;
  const auto nodes = io::ReadNodeStore(dir, "aaaa", c.grid.NodeCount(), &layouts);
  ASSERT_EQ(nodes.size(), 2u);
  EXPECT_TRUE(testing::SameBits(nodes.at(2).decision, c.nodes[2].decision));
  EXPECT_TRUE(testing::SameBits(nodes.at(4).decision, c.nodes[4].decision));  // NaN kept
  EXPECT_TRUE(testing::SameBits(nodes.at(2).objective_optimal, c.nodes[2].objective_optimal));
  EXPECT_TRUE(layouts.at(4).SameNodes(c.layout, nullptr));
  try {
    io::PrepareNodeStore(dir, "bbbb", {}, /*resume=*/true);
    FAIL() << "no error";
  } catch (const io::InputError& e) {
    EXPECT_THAT(e.what(), HasSubstr("other settings"));
  }
  io::PrepareNodeStore(dir, "bbbb", {}, /*resume=*/false);  // a fresh build starts afresh
  EXPECT_TRUE(io::ReadNodeStore(dir, "bbbb", c.grid.NodeCount(), nullptr).empty());
  std::filesystem::remove_all(dir.parent_path());
}

TEST(MapFigures, GridScriptPrintsValuesAndCrossesMarkedNodes) {
  io::GridPlotSpec spec;
  spec.x = {1.0, 2.0, 1.0};
  spec.y = {0.0, 0.0, 1.0};
  spec.value = {1.5, std::numeric_limits<double>::quiet_NaN(), 2.5};
  spec.marked = {0, 0, 1};
  const std::string script = io::GnuplotGridScript(spec, "x.png");
  EXPECT_THAT(script, HasSubstr("1 0 1.5 0\n"));
  EXPECT_THAT(script, HasSubstr("1 1 2.5 1\n"));
  EXPECT_THAT(script, ::testing::Not(HasSubstr("2 0 ")));  // NaN left out
  EXPECT_THAT(script, HasSubstr("with labels"));
  EXPECT_THAT(script, HasSubstr("infeasible"));
  // Only the marked nodes are crossed (column 4 selects them; 1/0 leaves a point out).
  EXPECT_THAT(script, HasSubstr("using 1:($4 > 0 ? $2 : 1/0) with points"));
  spec.value = {std::numeric_limits<double>::quiet_NaN()};
  EXPECT_TRUE(io::GnuplotGridScript(spec, "x.png").empty());
}

}  // namespace
}  // namespace rfekit::study
