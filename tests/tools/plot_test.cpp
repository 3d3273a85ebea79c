// Figures are drawn by gnuplot into PNG files, written atomically.
#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>
#include <utility>
#include <vector>

#include <gtest/gtest.h>

#include "tools/io/plot.h"

namespace rfekit::io {
namespace {

namespace fs = std::filesystem;

PlotSpec SinePlot() {
  PlotSpec spec;
  spec.title = "sine";
  spec.x_label = "t [s]";
  spec.y_label = "{/Symbol D}l";
  PlotSeries s;
  s.title = "rigid_optimal";
  for (int i = 0; i <= 20; ++i) {
    s.x.push_back(0.1 * i);
    s.y.push_back(std::sin(0.1 * i));
  }
  spec.series.push_back(s);
  return spec;
}

TEST(Plot, ScriptHoldsTheDataInlineAndPlainSeriesTitles) {
  const std::string script = GnuplotScript(SinePlot(), "out.png");
  EXPECT_NE(script.find("$d0 << EOD\n0 0\n"), std::string::npos) << script;
  EXPECT_NE(script.find("title \"rigid_optimal\" noenhanced"), std::string::npos) << script;
  EXPECT_NE(script.find("set output \"out.png\""), std::string::npos);
}

TEST(Plot, RendersAPngAndLeavesNoTemporary) {
  if (!GnuplotAvailable()) GTEST_SKIP() << "gnuplot is not installed";
  const fs::path dir = fs::temp_directory_path() / ("rfekit_plot_test_" + std::to_string(::getpid()));
  fs::remove_all(dir);
  std::string error;
  ASSERT_TRUE(RenderPlot(SinePlot(), dir / "sine.png", &error)) << error;
  std::ifstream png(dir / "sine.png", std::ios::binary);
  char magic[8] = {};
  png.read(magic, 8);
  EXPECT_EQ(std::string(magic + 1, 3), "PNG");
  int entries = 0;
  for ([[maybe_unused]] const auto& e : fs::directory_iterator(dir)) ++entries;
  EXPECT_EQ(entries, 1);
  fs::remove_all(dir);
}

TEST(Plot, EmptySpecIsAnErrorNotAFile) {
  std::string error;
  EXPECT_FALSE(RenderPlot(PlotSpec{}, fs::temp_directory_path() / "never.png", &error));
  EXPECT_EQ(error, "nothing to plot");
}

// Several figures with two gnuplot processes at once: each drawn whole (the same bytes as drawn
// alone), the errors in the figures' order, an empty one reported and not drawn, and nothing
// but the figures left in the folder (no script or figure temporary).
TEST(Plot, RendersSeveralAtOnceInOrderAndLeavesNoTemporary) {
  if (!GnuplotAvailable()) GTEST_SKIP() << "gnuplot is not installed";
  const fs::path dir =
      fs::temp_directory_path() / ("rfekit_plots_test_" + std::to_string(::getpid()));
  fs::remove_all(dir);
  PlotSpec wide = SinePlot();
  wide.width = 640;
  const PlotSpec empty;
  const std::vector<std::pair<const PlotSpec*, fs::path>> figures = {
      {&wide, dir / "a.png"}, {&empty, dir / "b.png"}, {&wide, dir / "c.png"},
      {&wide, dir / "d.png"}, {&wide, dir / "e.png"}};
  const std::vector<std::string> errors = RenderPlots(figures, 2);
  ASSERT_EQ(errors.size(), figures.size());
  EXPECT_EQ(errors[1], "nothing to plot");
  std::string error;
  ASSERT_TRUE(RenderPlot(wide, dir / "alone" / "a.png", &error)) << error;
  const auto bytes = [](const fs::path& path) {
    std::ifstream in(path, std::ios::binary);
    return std::string(std::istreambuf_iterator<char>(in), {});
  };
  const std::string alone = bytes(dir / "alone" / "a.png");
  ASSERT_FALSE(alone.empty());
  for (const size_t i : {0u, 2u, 3u, 4u}) {
    EXPECT_EQ(errors[i], "") << i;
    EXPECT_EQ(bytes(figures[i].second), alone) << figures[i].second;
  }
  fs::remove_all(dir / "alone");
  int entries = 0;
  for (const auto& e : fs::directory_iterator(dir)) {
    ++entries;
    EXPECT_EQ(e.path().filename().string().find(".tmp."), std::string::npos) << e.path();
  }
  EXPECT_EQ(entries, 4);
  fs::remove_all(dir);
}

}  // namespace
}  // namespace rfekit::io
