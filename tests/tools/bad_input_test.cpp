// Bad input at the command line (issue 7, docs/reliability.md): every file under tests/data/bad/
// and every bad option is run through the rfekit binary; each must exit with code 2, print one
// message (plus at most a hint line) naming the file:line:column (or the option), the key, what was
// expected and what was found, and write nothing to the output folder.
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <csignal>
#include <cstdio>
#include <thread>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <set>
#include <string>
#include <vector>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "tests/support/files.h"
#include "tests/support/run_command.h"
#include "tools/cli/cli.h"
#include "tools/cli/command_line.h"
#include "tools/io/drive_csv.h"
#include "tools/io/input_error.h"
#include "tools/io/model_file.h"

namespace rfekit::cli {
namespace {

namespace fs = std::filesystem;
using ::testing::HasSubstr;
using rfekit::testing::CommandResult;

const fs::path kBadDir = fs::path(RFEKIT_TEST_DATA_DIR) / "bad";
const fs::path kFuzzRegressionDir = fs::path(RFEKIT_SOURCE_DIR) / "tests" / "fuzz" / "regressions";

// Bad input is rejected while reading it, long before any simulation: a run that takes longer
// than this has not rejected it (the elements_too_many case used to hang).
constexpr int kTimeoutSeconds = 60;

fs::path FreshOutDir(const std::string& name) {
  return rfekit::testing::FreshTempDir("bad_input", name, false);
}

CommandResult RunWithTimeout(const std::string& args) {
  return rfekit::testing::RunShell("timeout " + std::to_string(kTimeoutSeconds) + " '" +
                                   RFEKIT_BINARY + "' " + args);
}

std::vector<std::string> Lines(const std::string& text) {
  std::vector<std::string> lines;
  std::size_t start = 0;
  while (start < text.size()) {
    const std::size_t end = text.find('\n', start);
    lines.push_back(text.substr(start, end == std::string::npos ? std::string::npos : end - start));
    if (end == std::string::npos) break;
    start = end + 1;
  }
  return lines;
}

// ---------------------------------------------------------------------------------------------
// Files: `position` is "LINE:COL" of the offending text, `key` the key path (empty for CSV and
// syntax errors), `expected` and `found` fragments of the two halves of the message.

struct BadFile {
  const char* file;
  const char* position;
  const char* key;
  const char* expected;
  const char* found;
  const char* options = "";  // more options of the command
};

const BadFile kBadFiles[] = {
    // Model files: types, ranges with units, required keys, syntax.
    {"syntax_error.toml", "3:8", "", "invalid TOML", "could not determine value type"},
    {"duplicate_key.toml", "3:8", "", "invalid TOML", "cannot redefine existing floating-point 'mass'"},
    {"unknown_key_with_hint.toml", "6:1", "boom.section[0].mass_per_lenght",
     "a known key of [[boom.section]]", "an unknown key"},
    {"unknown_table.toml", "2:2", "hoist_ropes", "a known top-level table", "an unknown key"},
    {"missing_section_ei.toml", "3:1", "boom.section[0].EI", "a positive number (N m^2)",
     "nothing: the key is required"},
    {"nan_load_mass.toml", "2:8", "load.mass", "a positive number (kg)", "nan (not a finite number)"},
    {"negative_load_mass.toml", "2:8", "load.mass", "a positive number (kg)", "-10000.0"},
    {"negative_gravity.toml", "2:11", "crane.gravity", "a positive number (m/s^2)", "-9.81"},
    {"zero_rope_ea.toml", "2:6", "hoist_rope.EA", "a positive number (N)", "0.0"},
    {"string_for_number.toml", "2:6", "hoist_rope.EA", "a positive number (N)",
     "\"3.9e7\" (a string)"},
    {"float_elements.toml", "2:12", "boom.elements", "an integer >= 1", "60.0 (a floating-point number)"},
    {"phi0_above_90.toml", "2:8", "crane.phi0", "a number in (0, 90) (degrees)", "95.0"},
    {"damping_ratio_one.toml", "2:17", "boom.damping_ratio", "a number in [0, 1) (dimensionless)",
     "1.0"},
    {"both_dampings.toml", "3:20", "boom.sde_damping_time",
     "at most one of damping_ratio and sde_damping_time", "both"},
    {"anchor_one_value.toml", "2:10", "luffing_rope.anchor", "a point [x, y] of two finite numbers (m)",
     "an array of 1 value"},
    {"interpolation_typo.toml", "2:17", "drive.torque.interpolation", "one of \"linear\", \"spline\"",
     "\"splin\""},
    {"phase_times_unordered.toml", "4:7", "lift.t_H", "phase times t_A < t_R < t_H < t_B (s)",
     "t_R = 3 s, t_H = 2 s"},
    {"wrong_initial_length.toml", "2:11", "drive.torque.initial",
     "n1 + n2 + 1 = 8 nodal values (units of m_N g r_b)", "7 values"},
    {"torque_initial_out_of_bounds.toml", "2:34", "drive.torque.initial[4]",
     "a value in [min, max] = [0, 1.8] (units of m_N g r_b)", "2.5"},
    {"dt_longer_than_lift.toml", "2:6", "integration.dt", "a number in (0, 9] (s)", "10.0"},
    {"output_dt_below_dt.toml", "3:13", "integration.output_dt", "a number >= 0.002 (s)", "0.001"},
    {"trapezoid_too_steep.toml", "3:14", "drive.acceleration.rope_speed",
     "trapezoid drum accelerations", "rope_speed = 5 m/s giving 4.16667 and -4.16667 rad/s^2"},
    // Model files: counts that size the model.
    {"elements_too_many.toml", "3:12", "boom.elements", "an integer in [1, 100000]", "2000000000"},
    {"section_elements_sum_too_large.toml", "11:12", "boom.section[1].elements",
     "summing to at most 100000", "a sum of 120000"},
    {"n1_too_large.toml", "3:6", "lift.n1", "an integer in [1, 10000]", "2147483647"},
    // Model files: physically inconsistent combinations.
    {"section_without_element.toml", "3:12", "boom.elements",
     "an integer >= the number of sections, 2 (at least one segment per section)", "1"},
    {"section_elements_zero.toml", "7:12", "boom.section[0].elements", "an integer >= 1", "0"},
    {"point_mass_beyond_tip.toml", "7:12", "boom.point_mass[0].position", "a number in [0, 30] (m)",
     "31.0"},
    {"anchor_on_boom_line.toml", "2:10", "luffing_rope.anchor",
     "a luffing-rope anchor above the boom line", "it lies on the boom line"},
    {"anchor_below_boom_line.toml", "3:10", "luffing_rope.anchor",
     "a luffing-rope anchor above the boom line", "it lies below the boom line"},
    {"deck_above_tip.toml", "2:14", "deck.mean_level",
     "below the boom tip height L sin(phi0) = 25.9808 m", "mean_level + heave_amplitude = 26 m"},
    {"drum_at_tip.toml", "3:8", "winch.drum", "a drum away from the boom tip [15, 25.9808] m",
     "m from the tip"},
    {"y_min_above_tip.toml", "3:9", "lift.y_min",
     "a target height below the boom tip height L sin(phi0) = 25.9808 m", "30 m"},
    // Physical ranges (docs/model-files.md) and the RFE division's own check, at their keys.
    {"section_length_overflow.toml", "4:10", "boom.section[0].length",
     "a positive number (m), at most 10000 in magnitude (the physical range of values in m)",
     "1.0e308"},
    {"massless_boom_tip.toml", "12:19", "boom.section[1].mass_per_length",
     "a boom whose last rfe has mass", "the tip rfe [12.5, 15] m has no mass"},
    // Model files: the crane kind and the criteria tables.
    {"unknown_crane_kind.toml", "3:8", "crane.kind", "one of \"onshore\"", "\"offshore\" (a string)"},
    {"constraint_without_bound.toml", "2:1", "constraint[0].max",
     "a bound max = ... or min = ... for a new constraint", "nothing: the key is required"},
    // A-frame model files ([crane] kind = "aframe" and one table): ranges of single keys.
    {"aframe_pitch_above_45.toml", "6:19", "vessel.pitch_amplitude", "a number in [0, 45] (degrees)",
     "50.0"},
    {"aframe_min_tension_one.toml", "6:15", "rope.min_tension", "a number in [0, 1) (dimensionless)",
     "1.0"},
    {"aframe_negative_load_mass.toml", "6:8", "load.mass", "a positive number (kg)", "-5000.0"},
    {"aframe_gamma_intervals_zero.toml", "6:19", "motion.gamma_intervals",
     "an integer >= 1 (uniform sub-intervals of gamma'')", "0"},
    {"aframe_output_dt_below_dt.toml", "7:13", "integration.output_dt", "a number >= 0.002 (s)", "0.001"},
    {"aframe_initial_rates_maybe.toml", "6:17", "motion.initial_rates", "one of \"zero\", \"free\"",
     "\"maybe\""},
    // Checks across keys: the message is at the first of the keys involved that the file writes.
    {"aframe_min_angle_above_max.toml", "6:13", "aframe.min_angle", "max_angle > min_angle (degrees)",
     "min_angle = 30, max_angle = 25"},
    {"aframe_angle_outside_limits.toml", "6:9", "aframe.angle",
     "an angle in [min_angle, max_angle] = [-25, 25] degrees", "30 degrees"},
    {"aframe_torque_limits_unordered.toml", "6:14", "winch.min_torque", "max_torque > min_torque",
     "min_torque = 2, max_torque = 2"},
    {"aframe_drum_at_top.toml", "10:8", "winch.drum", "a drum away from the A-frame's top [25, 13] m",
     "drum [25, 13] m"},
    // Keys and tables of the A-frame crane only.
    {"aframe_vessel_unknown_key.toml", "6:1", "vessel.heave_amplitud", "a known key of [vessel]",
     "an unknown key"},
    {"aframe_onshore_table.toml", "5:2", "deck", "a known top-level table", "an unknown key"},
    {"aframe_objective_onshore_channel.toml", "7:11", "objective.channel",
     "an output channel of the aframe crane", "\"elongation_ratio\""},
    {"modal_damping_ratios_too_many.toml", "5:24", "boom.modal_damping_ratios",
     "at most 100 ratios (the lowest modes; higher_mode_damping_ratio bounds the rest)",
     "101 ratios"},
    // Telescopic model files ([crane] kind = "telescopic"): its keys and the boom's overlaps.
    {"telescopic_foot_two_numbers.toml", "6:8", "slewing.foot",
     "a point [x, y, z] of three numbers (m) in the upper structure's frame", "2 numbers"},
    {"telescopic_braking_before_start_up_ends.toml", "7:7", "motion.t_H", "0 < t_R < t_H < T",
     "t_R = 4, t_H = 3, T = 12 s"},
    {"telescopic_target_beyond_two_turns.toml", "6:10", "slewing.target",
     "a number in [-720, 720] (degrees)", "1000.0"},
    {"telescopic_first_section_overlap.toml", "10:11", "boom.section[0].overlap",
     "0 for the first section (it starts at the boom's foot)", "1 m"},
    {"telescopic_overlap_whole_section.toml", "15:11", "boom.section[1].overlap",
     "less than this section's length and the previous one's, 6 m", "6 m"},
    // Drive CSV files (run with the built-in model: the torque variant, whose drive channel is
    // `torque` (a single channel's column may be called `value`), over the lift [0, 9] s).
    {"drive_empty.csv", "1:1", "", "a header 't,torque' and at least 2 rows", "no header"},
    {"drive_header_only.csv", "2:1", "", "at least 2 rows (t, torque)", "0 rows"},
    {"drive_one_row.csv", "2:1", "", "at least 2 rows (t, torque)", "1 row"},
    {"drive_missing_value_column.csv", "1:3", "", "exactly the columns 't' (s) and 'torque'",
     "column 'val'"},
    {"drive_no_t_column.csv", "1:1", "", "exactly the columns 't' (s) and 'torque'", "column 'time'"},
    {"drive_duplicate_column.csv", "1:3", "", "exactly the columns 't' (s) and 'torque'",
     "column 't' twice"},
    {"drive_three_cells.csv", "2:9", "", "2 cells (t, torque) per row", "3 cells"},
    {"drive_non_numeric.csv", "3:3", "", "a finite number in column torque", "'abc'"},
    {"drive_empty_cell.csv", "2:5", "", "a finite number in column torque", "an empty cell"},
    {"drive_nan.csv", "2:3", "", "a finite number in column torque", "'nan' (not a finite number)"},
    {"drive_inf.csv", "3:5", "", "a finite number in column torque", "'inf' (not a finite number)"},
    {"drive_time_not_increasing.csv", "4:1", "", "t strictly increasing, > 2 s", "found 2"},
    {"drive_starts_late.csv", "2:1", "", "a first time t <= 0 s (the drive must cover the run [0, 9] s)",
     "t = 1 s"},
    {"drive_ends_early.csv", "5:1", "", "a last time t >= 9 s (the drive must cover the run [0, 9] s)",
     "t = 5 s"},
    // Drive CSV files made for another crane kind or drive variant (their `# kind:` and
    // `# variant:` lines before the header).
    // (Without --variant a command takes the drive's own variant: the mistake is to ask for
    // another one.)
    {"drive_other_variant.csv", "3:1", "variant",
     "a drive of the torque variant (the one asked for)", "a drive of the acceleration variant",
     " --variant torque"},
    {"drive_other_kind.csv", "2:1", "kind", "a drive of the onshore crane",
     "a drive of the offshore crane"},
};

bool IsCsv(const std::string& file) { return file.size() > 4 && file.ends_with(".csv"); }

class BadInputFile : public ::testing::TestWithParam<BadFile> {};

TEST_P(BadInputFile, ExitsTwoWithOneMessageNamingFileLineKeyExpectedAndFound) {
  const BadFile& c = GetParam();
  const fs::path path = kBadDir / c.file;
  ASSERT_TRUE(fs::exists(path)) << path;
  const fs::path out = FreshOutDir(fs::path(c.file).stem().string());
  const std::string args = IsCsv(c.file)
                               ? "simulate --quiet --drive '" + path.string() + "' --out '" + out.string() + "'" + c.options
                               : "simulate '" + path.string() + "' --quiet --out '" + out.string() + "'";
  const CommandResult r = RunWithTimeout(args);
  EXPECT_EQ(r.exit_code, 2) << r.output;

  const std::vector<std::string> lines = Lines(r.output);
  ASSERT_FALSE(lines.empty());
  // One message line (plus at most a hint line), beginning with the file and position.
  EXPECT_LE(lines.size(), 2u) << r.output;
  if (lines.size() == 2) {
    EXPECT_EQ(lines[1].rfind("  hint: ", 0), 0u) << r.output;
  }
  const std::string& message = lines.front();
  const std::string head = path.string() + ":" + c.position + ": error: ";
  EXPECT_EQ(message.rfind(head, 0), 0u) << "message: " << message << "\nexpected start: " << head;
  if (*c.key != '\0') {
    EXPECT_THAT(message, HasSubstr(std::string("key '") + c.key + "': expected ")) << message;
  } else if (IsCsv(c.file)) {
    EXPECT_THAT(message, HasSubstr(": error: expected ")) << message;
  }
  EXPECT_THAT(message, HasSubstr(c.expected));
  EXPECT_THAT(message, HasSubstr(c.found));
  if (IsCsv(c.file) || *c.key != '\0') {  // "expected X, found Y" in that order
    const std::size_t e = message.find(c.expected);
    const std::size_t f = message.rfind(c.found);
    EXPECT_LT(e, f) << message;
  }
  // Bad input writes nothing.
  EXPECT_FALSE(fs::exists(out)) << out;
  fs::remove_all(out);
}

INSTANTIATE_TEST_SUITE_P(BadInput, BadInputFile, ::testing::ValuesIn(kBadFiles),
                         [](const auto& param_info) {
                           std::string n = fs::path(param_info.param.file).stem().string();
                           for (char& ch : n) ch = ch == '_' ? 'X' : ch;
                           return n + (IsCsv(param_info.param.file) ? "Csv" : "Toml");
                         });

// Every file in tests/data/bad/ is in the table above (a new bad file cannot go untested), and
// the collection is the "at least 30".
TEST(BadInput, EveryBadFileHasACase) {
  std::set<std::string> listed;
  for (const auto& c : kBadFiles) listed.insert(c.file);
  int files = 0;
  for (const auto& entry : fs::directory_iterator(kBadDir)) {
    ++files;
    EXPECT_TRUE(listed.count(entry.path().filename().string()))
        << entry.path() << " has no case in kBadFiles";
  }
  constexpr int kRequiredBadFiles = 30;  // issue 7
  EXPECT_GE(files, kRequiredBadFiles);
  EXPECT_EQ(static_cast<std::size_t>(files), listed.size());
}

// The same model file through `modes` (which reads only [boom]): the elements bound applies there
// too, and the message is the same.
TEST(BadInput, ModesRejectsTooManyElementsInsteadOfHanging) {
  const fs::path path = kBadDir / "elements_too_many.toml";
  const fs::path out = FreshOutDir("modes_elements");
  const CommandResult r = RunWithTimeout("modes '" + path.string() + "' --quiet --out '" + out.string() + "'");
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_THAT(r.output, HasSubstr(path.string() + ":3:12: error: key 'boom.elements': expected an "
                                                  "integer in [1, 100000]"));
  EXPECT_FALSE(fs::exists(out));
}

// ---------------------------------------------------------------------------------------------
// Options: unknown, wrong type, out of range, missing, contradictory. The message names the
// command and the option, and what was found.

struct BadOption {
  const char* name;
  const char* args;
  std::vector<const char*> fragments;
};

const BadOption kBadOptions[] = {
    {"UnknownCommand", "simulat", {"unknown command 'simulat'"}},
    {"UnknownOption", "simulate --time-step 0.001", {"rfekit simulate: error:", "time-step"}},
    {"UnknownOptionOptimize", "optimize --thread-count 2", {"rfekit optimize: error:", "thread-count"}},
    {"WrongTypeDouble", "simulate --dt abc",
     {"rfekit simulate: error:", "--dt expects a number (s), got 'abc'"}},
    {"WrongTypeInteger", "simulate --modes 3.5", {"--modes expects an integer, got '3.5'"}},
    {"IntegerOverflow", "optimize --threads 99999999999",
     {"--threads expects an integer, got '99999999999'"}},
    {"MissingArgument", "simulate --dt", {"--dt", "missing"}},
    // Arguments are quoted back with their control characters escaped (ESC, BEL).
    {"ControlCharacterInValue", "simulate --dt \"$(printf '1\\033x')\"",
     {"--dt expects a number (s), got '1\\x1bx'"}},
    // Boost's message substitution looped forever on a token holding a placeholder (fuzzer).
    {"PlaceholderInValue", "simulate --dt %value%", {"--dt expects a number (s), got '%value%'"}},
    {"PlaceholderInOption", "optimize --start%canonical_option%s 4",
     {"unrecognised option '--start%canonical_option%s'"}},
    {"ControlCharacterInFileName", "simulate \"$(printf 'a\\007b.toml')\"",
     {"a\\x07b.toml: error: expected a readable file, found no such file"}},
    {"DtOutOfRange", "simulate --dt 5", {"--dt must be in [1e-07, 0.1], got 5"}},
    {"DtNegative", "simulate --dt -0.001", {"--dt"}},
    {"DtNaN", "simulate --dt nan", {"--dt"}},
    {"ThreadsZero", "optimize --threads 0", {"--threads must be in [1, 1024], got 0"}},
    {"StartsZero", "optimize --starts 0", {"--starts must be in [1, 10000], got 0"}},
    {"MaxEvaluationsZero", "optimize --max-evaluations 0", {"--max-evaluations must be in [1"}},
    {"ElementsZero", "simulate --elements 0", {"--elements must be in [1, 100000], got 0"}},
    {"ModesElementsNegative", "modes --elements -3", {"--elements must be in", "got -3"}},
    {"ModesZero", "modes --modes 0", {"--modes must be in [1, 20], got 0"}},
    {"ModesMoreThanSdes", "simulate --modes 25", {"--modes 25 exceeds the 20 sdes of the boom"}},
    {"BadBoom", "simulate --boom flexible", {"--boom must be rigid, modal or full, got 'flexible'"}},
    {"BadBoomOptimize", "optimize --boom full", {"--boom must be rigid or modal", "got 'full'"}},
    {"BadVariant", "simulate --variant speed",
     {"--variant must be torque or acceleration for the onshore crane, got 'speed'"}},
    {"BadVariantOptimize", "optimize --variant speed",
     {"--variant must be torque or acceleration for the onshore crane, got 'speed'"}},
    {"BadIntegrator", "simulate --integrator euler", {"--integrator must be", "got 'euler'"}},
    {"BadMethod", "optimize --method simplex",
     {"--method must be hooke-jeeves, cobyla", "got 'simplex'"}},
    {"BadEigenMethod", "modes --method qr", {"--method must be auto, dense or sparse, got 'qr'"}},
    {"RigidContradictsModes", "simulate --boom rigid --modes 3", {"--boom rigid contradicts --modes 3"}},
    {"RigidContradictsModesOptimize", "optimize --boom rigid --modes 2",
     {"--boom rigid contradicts --modes 2"}},
    {"FullContradictsModes", "simulate --boom full --modes 2", {"--boom full contradicts --modes"}},
    {"TwoModels", "simulate a.toml b.toml", {"too many positional options"}},
    {"VerifyWithoutModel", "verify", {"rfekit verify: error: MODEL is required"}},
    {"VerifyWithoutDrive", "verify " RFEKIT_SOURCE_DIR "/examples/onshore.toml",
     {"rfekit verify: error: --drive CSV is required"}},
    {"MissingModelFile", "simulate /nonexistent/model.toml",
     {"/nonexistent/model.toml: error: expected a readable file, found no such file"}},
    {"MissingDriveFile", "simulate --drive /nonexistent/drive.csv",
     {"/nonexistent/drive.csv: error:", "no such file"}},
    {"ModelIsAFolder", "simulate " RFEKIT_SOURCE_DIR "/examples", {RFEKIT_SOURCE_DIR "/examples: error:"}},
};

class BadCommandLine : public ::testing::TestWithParam<BadOption> {};

TEST_P(BadCommandLine, ExitsTwoWithAMessageNamingTheOption) {
  const BadOption& c = GetParam();
  const fs::path out = FreshOutDir(c.name);
  // The common options go right after the command, so that the bad option stays last (e.g. a
  // missing argument).
  const std::string args = c.args;
  const std::size_t space = args.find(' ');
  const std::string command = args.substr(0, space);
  const std::string rest = space == std::string::npos ? "" : args.substr(space + 1);
  const CommandResult r =
      RunWithTimeout(command + " --quiet --out '" + out.string() + "' " + rest);
  EXPECT_EQ(r.exit_code, 2) << c.args << "\n" << r.output;
  for (const char* fragment : c.fragments) {
    EXPECT_THAT(r.output, HasSubstr(fragment)) << c.args;
  }
  EXPECT_THAT(r.output, ::testing::Not(HasSubstr("run failed"))) << r.output;
  EXPECT_FALSE(fs::exists(out)) << c.args << " wrote " << out;
  fs::remove_all(out);
}

INSTANTIATE_TEST_SUITE_P(BadInput, BadCommandLine, ::testing::ValuesIn(kBadOptions),
                         [](const auto& param_info) { return std::string(param_info.param.name); });

// ---------------------------------------------------------------------------------------------
// Fuzzer findings (tests/fuzz/regressions/): each input either loads or is rejected with an
// InputError naming the source; under the asan-ubsan preset any undefined behaviour fails here.

std::vector<fs::path> RegressionInputs(const std::string& kind) {
  std::vector<fs::path> files;
  const fs::path dir = kFuzzRegressionDir / kind;
  if (fs::exists(dir)) {
    for (const auto& e : fs::directory_iterator(dir)) files.push_back(e.path());
  }
  std::sort(files.begin(), files.end());
  return files;
}

TEST(FuzzRegression, ModelFileInputsLoadOrAreRejectedCleanly) {
  const auto files = RegressionInputs("model_file");
  EXPECT_FALSE(files.empty());
  for (const auto& f : files) {
    SCOPED_TRACE(f.string());
    const std::string text = io::ReadInputFile(f);
    for (int loader = 0; loader < 2; ++loader) {
      try {
        if (loader == 0) {
          (void)io::LoadModelFromString(text, "<fuzz>");
        } else {
          (void)io::LoadBeamSpecFromString(text, "<fuzz>");
        }
      } catch (const io::InputError& e) {
        const std::string what = e.what();
        EXPECT_EQ(what.rfind("<fuzz>", 0), 0u) << what;
        // One line plus an optional hint line: control characters from the file are escaped.
        const std::string first = what.substr(0, what.find("\n  hint: "));
        EXPECT_EQ(first.find('\n'), std::string::npos) << what;
        EXPECT_EQ(e.hint().find('\n'), std::string::npos) << what;
      }
    }
  }
}

// The command-line fuzzer's inputs (tests/fuzz/command_line_fuzzer.cpp: the first byte picks the
// command of AllCommandSpecs, the rest are arguments split at newlines). Each one hung Boost's
// message formatting once, so each is parsed in a child process with a deadline.
TEST(FuzzRegression, CommandLineInputsParseOrAreRejectedCleanly) {
  const std::vector<CommandSpec> specs = AllCommandSpecs();
  const auto files = RegressionInputs("command_line");
  EXPECT_FALSE(files.empty());
  for (const auto& f : files) {
    SCOPED_TRACE(f.string());
    const std::string text = io::ReadInputFile(f);
    ASSERT_FALSE(text.empty());
    const CommandSpec& spec = specs[static_cast<unsigned char>(text[0]) % specs.size()];
    std::vector<std::string> args(1);
    for (size_t i = 1; i < text.size(); ++i) {
      if (text[i] == '\n') {
        args.emplace_back();
      } else {
        args.back() += text[i];
      }
    }
    std::fflush(nullptr);
    const pid_t pid = ::fork();
    ASSERT_GE(pid, 0);
    if (pid == 0) {
      if (std::freopen("/dev/null", "w", stdout) == nullptr) ::_exit(5);
      try {
        (void)ParseCommandLine(spec, args);
        ::_exit(0);
      } catch (const UsageError& e) {
        ::_exit(std::string(e.what()).empty() ? 3 : 0);
      } catch (...) {
        ::_exit(4);
      }
    }
    int status = 0;
    const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(kTimeoutSeconds);
    while (::waitpid(pid, &status, WNOHANG) == 0) {
      if (std::chrono::steady_clock::now() > deadline) {
        ::kill(pid, SIGKILL);
        ::waitpid(pid, &status, 0);
        FAIL() << "parsing did not end within " << kTimeoutSeconds << " s";
      }
      std::this_thread::sleep_for(std::chrono::milliseconds(5));
    }
    ASSERT_TRUE(WIFEXITED(status));
    EXPECT_EQ(WEXITSTATUS(status), 0) << "3: an empty message, 4: another exception than UsageError";
  }
}

TEST(FuzzRegression, DriveCsvInputsReadOrAreRejectedCleanly) {
  for (const auto& f : RegressionInputs("drive_csv")) {
    SCOPED_TRACE(f.string());
    try {
      const io::DriveCsv csv = io::ReadDriveCsvFromString(io::ReadInputFile(f), "<fuzz>");
      EXPECT_GE(csv.t.size(), 2u);
    } catch (const io::InputError& e) {
      EXPECT_EQ(std::string(e.what()).rfind("<fuzz>:", 0), 0u) << e.what();
    }
  }
}

// The control of the aframe_*.toml files: the minimal file they are made from, without an
// error, loads and runs (each is this file plus one table or key, so its error is the only one).
// On the rigid A-frame with the default data and zero drives the passive Omega is 4.88903 m
// (docs/aframe-crane.md).
TEST(BadInput, TheMinimalAFrameFileWithoutErrorLoadsAndRuns) {
  const fs::path dir = FreshOutDir("aframe_control");
  fs::create_directories(dir);
  const fs::path model = dir / "minimal.toml";
  {
    std::ofstream file(model);
    file << "# The minimal A-frame model file: every other key takes its default.\n"
            "[crane]\n"
            "kind = \"aframe\"\n";
  }
  const fs::path out = dir / "out";
  const CommandResult r =
      RunWithTimeout("simulate '" + model.string() + "' --boom rigid --out '" + out.string() + "'");
  EXPECT_EQ(r.exit_code, 0) << r.output;
  EXPECT_THAT(r.output, HasSubstr("Omega = 4.88903, feasible")) << r.output;
  EXPECT_TRUE(fs::exists(out / "summary.json"));
  fs::remove_all(dir);
}

}  // namespace
}  // namespace rfekit::cli
