// Plausibility warnings (crane/plausibility.h, tools/io/plausibility.h): valid values far from
// what cranes have — unit mistakes — are warned about at their key's line before any work, and
// are errors under --strict; the shipped models raise none. The boom's two figures are checked
// against the Euler-Bernoulli cantilever written here.
#include "crane/plausibility.h"

#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <numbers>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "tests/support/files.h"
#include "tests/support/run_command.h"
#include "tools/io/model_edit.h"
#include "tools/io/model_file.h"
#include "tools/io/plausibility.h"

namespace rfekit::io {
namespace {

namespace fs = std::filesystem;
using ::testing::HasSubstr;
using ::testing::Not;
using rfekit::testing::RunRfekit;

using rfekit::testing::ReadAll;

TEST(Plausibility, TheShippedModelsRaiseNoWarning) {
  EXPECT_TRUE(PlausibilityWarnings(LoadBuiltinModel()).empty());
  for (const char* name :
       {"onshore.toml", "onshore-beta0.toml", "onshore-modal-damping.toml", "aframe.toml"}) {
    const LoadedModel m = LoadModel(fs::path(RFEKIT_SOURCE_DIR) / "examples" / name);
    const auto w = PlausibilityWarnings(m);
    EXPECT_TRUE(w.empty()) << name << ": " << (w.empty() ? "" : w.front());
  }
}

// A uniform cantilever without point masses: f1 = (1.8751^2 / 2 pi) sqrt(EI / (mu L^4)) and the
// tip deflection under its own weight mu g L^4 / (8 EI). The 40-sde chain agrees within 1 % (the
// lumped division converges as 1/n^2); the notes carry these values when EI is 1000 times too
// small (kN m^2 written as N m^2).
TEST(Plausibility, BoomFiguresMatchTheEulerBernoulliCantilever) {
  rfe::BeamSpec boom;
  boom.elements = 40;
  rfe::BeamSection s;
  s.length = 30.0;
  s.EI = 1.5e6;
  s.mass_per_length = 266.7;
  boom.sections = {s};
  const auto notes = crane::BoomPlausibility(boom, 9.81);
  ASSERT_EQ(notes.size(), 2u);
  const double f1 = 1.87510407 * 1.87510407 / (2.0 * std::numbers::pi) *
                    std::sqrt(s.EI / (s.mass_per_length * std::pow(s.length, 4)));
  EXPECT_NEAR(notes[0].value, f1, 0.01 * f1);
  EXPECT_EQ(notes[0].unit, "Hz");
  EXPECT_EQ(notes[0].key, "boom.section[0].EI");
  const double tip = s.mass_per_length * 9.81 * std::pow(s.length, 4) / (8.0 * s.EI);
  EXPECT_NEAR(notes[1].value, tip / s.length, 0.01 * tip / s.length);
  // The same boom with EI in N m^2 is plausible.
  boom.sections[0].EI = 1.5e9;
  EXPECT_TRUE(crane::BoomPlausibility(boom, 9.81).empty());
}

// Unit mistakes in the onshore example: each warned about at its line, nothing else changed;
// --strict makes the first an error (exit 2) before any work.
TEST(Plausibility, UnitMistakesAreWarnedAtTheirLine) {
  const fs::path dir = fs::temp_directory_path() / ("rfekit_plausibility_" + std::to_string(::getpid()));
  fs::remove_all(dir);
  fs::create_directories(dir);
  const std::string text = ReadAll(fs::path(RFEKIT_SOURCE_DIR) / "examples/onshore.toml");
  const auto write = [&](const std::string& name, const std::string& key, double value) {
    const fs::path path = dir / name;
    std::ofstream(path) << WithModelValue(text, name, key, value);
    const auto [line, column] = KeyPosition(ReadAll(path), key);
    return std::make_pair(path, path.string() + ":" + std::to_string(line) + ":" +
                                    std::to_string(column) + ": warning: key '" + key + "': ");
  };
  const auto [tonnes, tonnes_at] = write("tonnes.toml", "load.mass", 15.0);
  const auto [kilo, kilo_at] = write("kilo.toml", "boom.section[0].EI", 1.5e6);
  const auto [radians, radians_at] = write("radians.toml", "crane.phi0", 1.047);
  const std::string out = " --out '" + (dir / "out").string() + "' --quiet";
  const auto t = RunRfekit("simulate '" + tonnes.string() + "'" + out);
  EXPECT_EQ(t.exit_code, 0) << t.output;
  EXPECT_THAT(t.output, HasSubstr(tonnes_at + "the load's mass is 15 kg, outside the usual 50 ... "
                                             "1e6 kg (is it in tonnes? the file takes kg)"));
  const auto k = RunRfekit("simulate '" + kilo.string() + "'" + out);
  EXPECT_THAT(k.output, HasSubstr(kilo_at + "the boom's first clamped bending frequency is "));
  EXPECT_THAT(k.output, HasSubstr("is EI in kN m^2? the file takes N m^2"));
  const auto r = RunRfekit("simulate '" + radians.string() + "'" + out);
  EXPECT_THAT(r.output, HasSubstr(radians_at + "the luffing angle phi0 is 1.05 degrees"));
  EXPECT_THAT(r.output, HasSubstr("is it in radians? the file takes degrees"));

  fs::remove_all(dir / "out");
  const auto strict = RunRfekit("optimize '" + tonnes.string() + "' --strict" + out);
  EXPECT_EQ(strict.exit_code, 2) << strict.output;
  EXPECT_THAT(strict.output, HasSubstr(tonnes.string() + ":"));
  EXPECT_THAT(strict.output, HasSubstr("error: key 'load.mass': expected the load's mass within "
                                       "the usual 50 ... 1e6 kg (--strict"));
  EXPECT_THAT(strict.output, HasSubstr("found 15 kg"));
  EXPECT_THAT(strict.output, Not(HasSubstr("evaluations")));
  EXPECT_FALSE(fs::exists(dir / "out"));
  fs::remove_all(dir);
}

}  // namespace
}  // namespace rfekit::io
