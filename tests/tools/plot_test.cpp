// Figures are drawn by gnuplot into PNG files, written atomically.
#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <fstream>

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

}  // namespace
}  // namespace rfekit::io
