// The report's animation (tools/io/animation.h, crane::CraneDefinition::Sketch): the frames follow
// the recorded motion — the load drawn where the trajectory has it at each frame's time, the
// boom's top where its luffing angle and magnified deflection put it — and the page's script
// animates every run on one clock.
#include "tools/io/animation.h"

#include <cmath>
#include <regex>
#include <string>
#include <vector>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "crane/simulator.h"
#include "tools/io/model_file.h"
#include "tools/study/solve.h"

namespace rfekit::io {
namespace {

using ::testing::HasSubstr;

study::StudyRun SimulateInitial(const crane::CraneDefinition& crane, crane::BoomForm form) {
  const auto model = crane.Build({form, form == crane::BoomForm::kModal ? 3 : 0, 0, ""});
  const crane::DriveProblem p = crane.Problem(*model);
  return study::SimulateDrives(*model, p.criteria, p.parameterisation.Build(p.initial_decision),
                               crane::SimulationOptions{}, "initial", /*record=*/true);
}

// The flat [x0, y0, x1, y1, ...] lists of frame `f` of run `r` in the page's script (each run's
// frames on a line of their own: "[[[x,y,...],[...]],[[...]],...]").
std::vector<std::vector<double>> FrameOf(const std::string& html, int r, int f) {
  std::size_t at = html.find("runs: [");
  for (int k = 0; k <= r; ++k) at = html.find('\n', at) + 1;
  const std::string line = html.substr(at, html.find('\n', at) - at);
  int depth = 0, frame = -1;
  std::size_t begin = 0;
  for (std::size_t i = 0; i < line.size(); ++i) {
    if (line[i] == '[') {
      if (++depth == 2 && ++frame == f) begin = i;
    } else if (line[i] == ']') {
      if (depth-- == 2 && frame == f) {
        const std::string text = line.substr(begin + 1, i - begin - 1);
        std::vector<std::vector<double>> shapes;
        const std::regex shape(R"(\[([^\[\]]*)\])");
        for (auto it = std::sregex_iterator(text.begin(), text.end(), shape);
             it != std::sregex_iterator(); ++it) {
          std::vector<double> xy;
          const std::string list = (*it)[1];
          std::size_t p = 0;
          while (p < list.size()) {
            const std::size_t comma = list.find(',', p);
            xy.push_back(std::stod(list.substr(p, comma - p)));
            if (comma == std::string::npos) break;
            p = comma + 1;
          }
          shapes.push_back(xy);
        }
        return shapes;
      }
    }
  }
  return {};
}

TEST(Animation, OnshoreFramesFollowTheRecordedMotion) {
  const LoadedModel m = LoadBuiltinModel();
  const study::StudyRun run = SimulateInitial(*m.crane, crane::BoomForm::kModal);
  ASSERT_TRUE(run.result.ok);
  const crane::Trajectory& tr = run.trajectory;
  const Animation a = AnimateRuns(*m.crane, {{"initial", &tr}, {"again", &tr}}, 50);
  ASSERT_FALSE(a.html.empty());
  EXPECT_EQ(a.frames, 50);
  // The deflection (a few cm on the 30 m boom) is magnified to show.
  EXPECT_GE(a.magnify, 10.0);
  EXPECT_THAT(a.html, HasSubstr("id=\"anim-slider\" min=\"0\" max=\"49\""));
  EXPECT_THAT(a.html, HasSubstr("id=\"anim1\""));
  const int xn = tr.channels().Index("x_N"), yn = tr.channels().Index("y_N");
  const int phi = tr.channels().Index("phi"), w = tr.channels().Index("tip_deflection");
  const double L = 30.0;
  for (const int f : {0, 49}) {
    const int row = f == 0 ? 0 : tr.rows() - 1;
    const auto shapes = FrameOf(a.html, 0, f);
    ASSERT_EQ(shapes.size(), 5u) << f;  // two grounds, boom, rope, load
    EXPECT_NEAR(shapes[4][0], tr.value(row, xn), 1e-3) << f;
    EXPECT_NEAR(shapes[4][1], tr.value(row, yn), 1e-3) << f;
    // The boom's top: L (cos phi, sin phi) + magnify w (-sin phi, cos phi).
    const double p = tr.value(row, phi), d = a.magnify * tr.value(row, w);
    const auto& boom = shapes[2];
    EXPECT_NEAR(boom[boom.size() - 2], L * std::cos(p) - d * std::sin(p), 1e-3) << f;
    EXPECT_NEAR(boom[boom.size() - 1], L * std::sin(p) + d * std::cos(p), 1e-3) << f;
    EXPECT_EQ(FrameOf(a.html, 1, f), shapes);  // the second run: the same trajectory
  }
  EXPECT_NE(FrameOf(a.html, 0, 0), FrameOf(a.html, 0, 25));  // it moves
}

TEST(Animation, AFrameIsDrawnOnItsVessel) {
  const LoadedModel m = LoadModel(std::string(RFEKIT_SOURCE_DIR) + "/examples/aframe.toml");
  const study::StudyRun run = SimulateInitial(*m.crane, crane::BoomForm::kRigid);
  ASSERT_TRUE(run.result.ok);
  const Animation a = AnimateRuns(*m.crane, {{"passive", &run.trajectory}}, 30);
  ASSERT_FALSE(a.html.empty());
  const crane::Trajectory& tr = run.trajectory;
  const auto shapes = FrameOf(a.html, 0, 29);
  ASSERT_EQ(shapes.size(), 5u);  // sea, hull, frame, rope, load
  // The frame's top is the sheave the trajectory records (the rigid frame: no deflection).
  const auto& frame = shapes[2];
  EXPECT_NEAR(frame[frame.size() - 2], tr.value(tr.rows() - 1, tr.channels().Index("x_S")), 1e-3);
  EXPECT_NEAR(frame[frame.size() - 1], tr.value(tr.rows() - 1, tr.channels().Index("z_S")), 1e-3);
  EXPECT_NEAR(shapes[4][1], tr.value(tr.rows() - 1, tr.channels().Index("z_N")), 1e-3);
}

}  // namespace
}  // namespace rfekit::io
