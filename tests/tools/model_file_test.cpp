// Model files: examples load to the documented defaults, and every malformed input gives a
// message naming file:line:col, the key, the expectation with its unit and what was found.

#include "tools/io/model_file.h"

#include <array>
#include <cmath>
#include <filesystem>
#include <functional>
#include <numbers>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "crane/onshore/onshore_crane.h"
#include "tests/support/onshore.h"
#include "tools/io/crane_kinds.h"
#include "tools/io/input_error.h"

namespace rfekit::io {
namespace {

const std::filesystem::path kSourceDir = RFEKIT_SOURCE_DIR;
const std::filesystem::path kDataDir = RFEKIT_TEST_DATA_DIR;

// One valid section, for the damping cases.
#define RFEKIT_DOC_SECTION "[[boom.section]]\nlength = 30.0\nEI = 1.5e9\nmass_per_length = 266.67\n"

// Field-by-field comparison, exact: the example writes the defaults as decimal literals that
// round-trip to the same doubles (and the angles go through the same expression deg * pi / 180),
// so any difference is a real mismatch between the file and the struct.
void ExpectSameBoom(const rfe::BeamSpec& a, const rfe::BeamSpec& b) {
  EXPECT_EQ(a.elements, b.elements);
  EXPECT_EQ(a.damping_ratio, b.damping_ratio);
  EXPECT_EQ(a.sde_damping_time, b.sde_damping_time);
  ASSERT_EQ(a.sections.size(), b.sections.size());
  for (std::size_t i = 0; i < a.sections.size(); ++i) {
    SCOPED_TRACE("section " + std::to_string(i));
    EXPECT_EQ(a.sections[i].length, b.sections[i].length);
    EXPECT_EQ(a.sections[i].EI, b.sections[i].EI);
    EXPECT_EQ(a.sections[i].EI_lateral, b.sections[i].EI_lateral);
    EXPECT_EQ(a.sections[i].GJ, b.sections[i].GJ);
    EXPECT_EQ(a.sections[i].EA, b.sections[i].EA);
    EXPECT_EQ(a.sections[i].mass_per_length, b.sections[i].mass_per_length);
    EXPECT_EQ(a.sections[i].elements, b.sections[i].elements);
  }
  ASSERT_EQ(a.point_masses.size(), b.point_masses.size());
  for (std::size_t i = 0; i < a.point_masses.size(); ++i) {
    SCOPED_TRACE("point mass " + std::to_string(i));
    EXPECT_EQ(a.point_masses[i].position, b.point_masses[i].position);
    EXPECT_EQ(a.point_masses[i].mass, b.point_masses[i].mass);
    EXPECT_EQ(a.point_masses[i].inertia, b.point_masses[i].inertia);
  }
}

void ExpectSameModel(const crane::onshore::OnshoreCraneParams& a, const crane::onshore::OnshoreCraneParams& b) {
  EXPECT_EQ(a.name, b.name);
  EXPECT_EQ(a.gravity, b.gravity);
  EXPECT_EQ(a.phi0, b.phi0);
  ExpectSameBoom(a.boom, b.boom);
  EXPECT_EQ(a.luffing.anchor, b.luffing.anchor);
  EXPECT_EQ(a.luffing.stiffness, b.luffing.stiffness);
  EXPECT_EQ(a.luffing.damping, b.luffing.damping);
  EXPECT_EQ(a.winch.drum, b.winch.drum);
  EXPECT_EQ(a.winch.radius, b.winch.radius);
  EXPECT_EQ(a.winch.inertia, b.winch.inertia);
  EXPECT_EQ(a.winch.viscous_damping, b.winch.viscous_damping);
  EXPECT_EQ(a.rope.EA, b.rope.EA);
  EXPECT_EQ(a.rope.damping_time, b.rope.damping_time);
  EXPECT_EQ(a.load.mass, b.load.mass);
  EXPECT_EQ(a.deck.mean_level, b.deck.mean_level);
  EXPECT_EQ(a.deck.heave_amplitude, b.deck.heave_amplitude);
  EXPECT_EQ(a.deck.heave_frequency, b.deck.heave_frequency);
  EXPECT_EQ(a.deck.heave_phase, b.deck.heave_phase);
  EXPECT_EQ(a.deck.contact_stiffness, b.deck.contact_stiffness);
  EXPECT_EQ(a.deck.contact_damping, b.deck.contact_damping);
  EXPECT_EQ(a.deck.friction_coefficient, b.deck.friction_coefficient);
  EXPECT_EQ(a.deck.friction_velocity, b.deck.friction_velocity);
  EXPECT_EQ(a.lift.t_A, b.lift.t_A);
  EXPECT_EQ(a.lift.t_R, b.lift.t_R);
  EXPECT_EQ(a.lift.t_H, b.lift.t_H);
  EXPECT_EQ(a.lift.t_B, b.lift.t_B);
  EXPECT_EQ(a.lift.n1, b.lift.n1);
  EXPECT_EQ(a.lift.n2, b.lift.n2);
  EXPECT_EQ(a.lift.y_min, b.lift.y_min);
  EXPECT_EQ(a.lift.rope_speed_tolerance, b.lift.rope_speed_tolerance);
  EXPECT_EQ(a.lift.no_recontact, b.lift.no_recontact);
  EXPECT_EQ(a.torque_drive.initial, b.torque_drive.initial);
  EXPECT_EQ(a.torque_drive.min, b.torque_drive.min);
  EXPECT_EQ(a.torque_drive.max, b.torque_drive.max);
  EXPECT_EQ(a.torque_drive.interpolation, b.torque_drive.interpolation);
  EXPECT_EQ(a.acceleration_drive.rope_speed, b.acceleration_drive.rope_speed);
  EXPECT_EQ(a.acceleration_drive.initial, b.acceleration_drive.initial);
  EXPECT_EQ(a.acceleration_drive.min, b.acceleration_drive.min);
  EXPECT_EQ(a.acceleration_drive.max, b.acceleration_drive.max);
  EXPECT_EQ(a.acceleration_drive.interpolation, b.acceleration_drive.interpolation);
  EXPECT_EQ(a.integration.dt, b.integration.dt);
  EXPECT_EQ(a.integration.output_dt, b.integration.output_dt);
}

TEST(ModelFile, OnshoreExampleLoadsToTheStructDefaults) {
  const auto loaded = test::LoadOnshoreParams(kSourceDir / "examples/onshore.toml");
  ExpectSameModel(loaded, crane::onshore::OnshoreCraneParams{});
}

TEST(ModelFile, BuiltinModelIsTheOnshoreExample) {
  // The embedded text is the file itself (an empty text would also load to the defaults).
  EXPECT_EQ(std::string(kBuiltinModelToml), ReadInputFile(kSourceDir / "examples/onshore.toml"));
  ExpectSameModel(test::LoadBuiltinOnshoreParams(), crane::onshore::OnshoreCraneParams{});
}

TEST(ModelFile, OnshoreExampleValuesAreTheProposalOfModels44) {
  // Independent of the struct: the proposed parameter set of docs/onshore-crane.md typed in here.
  const auto p = test::LoadOnshoreParams(kSourceDir / "examples/onshore.toml");
  constexpr double kRoundOff = 1e-12;  // relative, decimal -> double conversions
  EXPECT_NEAR(p.phi0, std::numbers::pi / 3.0, kRoundOff);
  EXPECT_NEAR(p.deck.heave_phase, std::numbers::pi / 2.0, kRoundOff);
  EXPECT_NEAR(p.boom.Length(), 30.0, kRoundOff);
  EXPECT_NEAR(p.boom.sections[0].mass_per_length * 30.0, 8000.0, 8000.0 * kRoundOff);
  EXPECT_EQ(p.boom.sections[0].EI, 1.5e9);
  EXPECT_EQ(p.boom.point_masses[0].mass, 500.0);
  EXPECT_EQ(p.boom.elements, 20);
  EXPECT_EQ(p.rope.EA, 3.9e7);
  EXPECT_EQ(p.winch.inertia, 1.5e4);
  EXPECT_EQ(p.load.mass, 1e4);
  EXPECT_EQ(p.torque_drive.initial.size(), 8u);
  EXPECT_EQ(p.torque_drive.max, 1.8);
  EXPECT_TRUE(p.acceleration_drive.initial.empty());
}

TEST(ModelFile, EmptyFileGivesTheDefaults) {
  ExpectSameModel(test::LoadOnshoreParamsFromString(""), crane::onshore::OnshoreCraneParams{});
}

TEST(ModelFile, BoomExampleLoads) {
  const rfe::BeamSpec b = LoadBeamSpec(kSourceDir / "examples/boom.toml");
  EXPECT_EQ(b.elements, 60);
  ASSERT_EQ(b.sections.size(), 1u);
  EXPECT_EQ(b.sections[0].length, 30.0);
  EXPECT_EQ(b.sections[0].EI, 8.2e8);
  EXPECT_EQ(b.sections[0].EA, 7.9e9);
  EXPECT_EQ(b.sections[0].mass_per_length, 297.0);
  EXPECT_EQ(b.sections[0].elements, 0);  // its share of the 60
  EXPECT_FALSE(b.sections[0].EI_lateral.has_value());
  EXPECT_FALSE(b.sections[0].GJ.has_value());
  EXPECT_TRUE(b.point_masses.empty());
  EXPECT_FALSE(b.damping_ratio.has_value());
  EXPECT_FALSE(b.sde_damping_time.has_value());
}

TEST(ModelFile, BeamSpecOfTheCraneExampleIsTheDefaultBoom) {
  ExpectSameBoom(LoadBeamSpec(kSourceDir / "examples/onshore.toml"),
                 crane::onshore::OnshoreCraneParams::DefaultBoom());
}

TEST(ModelFile, ModelHasCraneTellsBoomFilesFromCraneFiles) {
  EXPECT_TRUE(ModelHasCrane(kSourceDir / "examples/onshore.toml"));
  EXPECT_FALSE(ModelHasCrane(kSourceDir / "examples/boom.toml"));
  EXPECT_TRUE(ModelHasCraneFromString("[load]\nmass = 1.0\n"));
}

TEST(ModelFile, IntegersAreAcceptedForFloats) {
  const auto p = test::LoadOnshoreParamsFromString("[load]\nmass = 5000\n[crane]\nphi0 = 45\n");
  EXPECT_EQ(p.load.mass, 5000.0);
  EXPECT_EQ(p.phi0, 45.0 * std::numbers::pi / 180.0);
}

TEST(ModelFile, ABoomTableDescribesTheWholeBoom) {
  // Several sections, point masses and section elements; absent keys take BeamSpec defaults.
  const auto p = test::LoadOnshoreParamsFromString(
      "[boom]\nelements = 30\nsde_damping_time = 0.002\n"
      "[[boom.section]]\nlength = 20.0\nEI = 2e9\nmass_per_length = 300\nGJ = 1e8\n"
      "[[boom.section]]\nlength = 10.0\nEI = 1e9\nmass_per_length = 200\nelements = 12\n"
      "EI_lateral = 3e9\n"
      "[[boom.point_mass]]\nposition = 30\nmass = 400\ninertia = 10\n");
  const rfe::BeamSpec& b = p.boom;
  EXPECT_EQ(b.elements, 30);
  EXPECT_FALSE(b.damping_ratio.has_value());
  EXPECT_EQ(b.sde_damping_time, 0.002);
  ASSERT_EQ(b.sections.size(), 2u);
  EXPECT_EQ(b.sections[0].GJ, 1e8);
  EXPECT_EQ(b.sections[0].elements, 0);
  EXPECT_EQ(b.sections[1].elements, 12);
  EXPECT_EQ(b.sections[1].EI_lateral, 3e9);
  ASSERT_EQ(b.point_masses.size(), 1u);
  EXPECT_EQ(b.point_masses[0].inertia, 10.0);
  EXPECT_EQ(b.Length(), 30.0);
}

TEST(ModelFile, DampingModelsAreRead) {
  // docs/model-files.md [boom]: the default is the stiffness model, unchanged.
  EXPECT_EQ(test::LoadOnshoreParamsFromString("").boom.damping_model,
            rfe::DampingModel::kStiffness);
  const rfe::BeamSpec modal = LoadBeamSpecFromString(
      "[boom]\ndamping_model = \"modal\"\nmodal_damping_ratios = [0.02, 0.025, 0.03]\n"
      "higher_mode_damping_ratio = 0.05\n" RFEKIT_DOC_SECTION);
  EXPECT_EQ(modal.damping_model, rfe::DampingModel::kModal);
  EXPECT_EQ(modal.modal_damping_ratios, (std::vector<double>{0.02, 0.025, 0.03}));
  EXPECT_EQ(modal.higher_mode_damping_ratio, 0.05);
  EXPECT_FALSE(modal.damping_ratio.has_value());
  const rfe::BeamSpec rayleigh = LoadBeamSpecFromString(
      "[boom]\ndamping_model = \"rayleigh\"\nrayleigh_modes = [1, 3]\n"
      "rayleigh_damping_ratios = [0.02, 0.03]\n" RFEKIT_DOC_SECTION);
  EXPECT_EQ(rayleigh.damping_model, rfe::DampingModel::kRayleigh);
  EXPECT_EQ(rayleigh.rayleigh_modes, (std::array<int, 2>{1, 3}));
  EXPECT_EQ(rayleigh.rayleigh_damping_ratios, (std::array<double, 2>{0.02, 0.03}));
  // The example file of the modal model loads, and only its damping differs from onshore.toml.
  auto example = test::LoadOnshoreParams(kSourceDir / "examples/onshore-modal-damping.toml");
  EXPECT_EQ(example.boom.damping_model, rfe::DampingModel::kModal);
  EXPECT_EQ(example.name, "onshore-modal-damping");
  example.boom = crane::onshore::OnshoreCraneParams{}.boom;
  example.name = crane::onshore::OnshoreCraneParams{}.name;
  ExpectSameModel(example, crane::onshore::OnshoreCraneParams{});
}

TEST(ModelFile, TheShortExampleOfTheDocsLoads) {
  // docs/model-files.md, "A short example".
  const auto p = test::LoadOnshoreParamsFromString(
      "[crane]\nphi0 = 55.0\n[boom]\nelements = 24\ndamping_ratio = 0.02\n"
      "[[boom.section]]\nlength = 20.0\nEI = 2.0e9\nmass_per_length = 300.0\n"
      "[[boom.section]]\nlength = 10.0\nEI = 1.2e9\nmass_per_length = 200.0\n"
      "[[boom.point_mass]]\nposition = 30.0\nmass = 500.0\n"
      "[load]\nmass = 8000.0\n[deck]\nheave_amplitude = 0.5\n");
  EXPECT_EQ(p.boom.sections.size(), 2u);
  EXPECT_EQ(p.load.mass, 8000.0);
  EXPECT_EQ(p.deck.heave_amplitude, 0.5);
  EXPECT_EQ(p.deck.mean_level, crane::onshore::DeckParams{}.mean_level);
}

TEST(ModelFile, SplineAndAccelerationNodesAreRead) {
  const auto p = test::LoadOnshoreParamsFromString(
      "[drive.torque]\ninterpolation = \"spline\"\n"
      "[drive.acceleration]\ninitial = [0.4, 0.4, 0.4, 0.4, 0, -0.4, -0.4, -0.4]\n");
  EXPECT_EQ(p.torque_drive.interpolation, optim::DriveInterpolation::kCubicSpline);
  ASSERT_EQ(p.acceleration_drive.initial.size(), 8u);
  EXPECT_EQ(p.acceleration_drive.initial[5], -0.4);
}

// ---------------------------------------------------------------------------------------------
// The crane kind ([crane] kind, "onshore" by default) and the criteria tables ([objective],
// [[constraint]]) that change the kind's default objective and constraints.

TEST(ModelFile, TheKindIsOnshoreUnlessTheFileNamesAnother) {
  const LoadedModel absent = LoadModelFromString("");
  const LoadedModel given = LoadModelFromString("[crane]\nkind = \"onshore\"\n", "k.toml");
  EXPECT_EQ(absent.crane->Kind(), "onshore");
  EXPECT_EQ(given.crane->Kind(), "onshore");
  ExpectSameModel(test::OnshoreParams(given), crane::onshore::OnshoreCraneParams{});
  EXPECT_EQ(absent.source, "<string>");
  EXPECT_EQ(given.source, "k.toml");
  EXPECT_EQ(given.text, "[crane]\nkind = \"onshore\"\n");
  const LoadedModel builtin = LoadBuiltinModel();
  EXPECT_EQ(builtin.source, "built-in");
  EXPECT_EQ(builtin.text, std::string(kBuiltinModelToml));
  EXPECT_TRUE(builtin.crane->overrides().empty());
}

TEST(ModelFile, ObjectiveAndConstraintTablesChangeTheKindsCriteria) {
  const LoadedModel m = LoadModelFromString(
      "[objective]\nfunctional = \"rms\"\nchannel = \"rope_force\"\nwindow = \"[t_A, t_B)\"\n"
      "[[constraint]]\nname = \"final_height\"\nmin = 1.5\nmargin = 0.05\n"
      "[[constraint]]\nname = \"max_torque\"\nenabled = false\n"
      "[[constraint]]\nname = \"max_sway\"\nfunctional = \"max_abs\"\nchannel = \"x_N\"\n"
      "window = \"[t_R, 9.0]\"\nmax = 30.0\nscale = 0.5\ndescription = \"load sway\"\n");
  for (const char* variant : {"torque", "acceleration"}) {
    SCOPED_TRACE(variant);
    const crane::Criteria defaults = m.crane->DefaultCriteria(variant);
    const crane::Criteria c = m.crane->CriteriaFor(variant);
    // The kind's own criteria are unchanged; the model file's apply on top of them.
    EXPECT_EQ(defaults.objective.channel, "elongation_ratio");
    EXPECT_EQ(c.objective.statistic, crane::Statistic::kRms);
    EXPECT_EQ(c.objective.channel, "rope_force");
    EXPECT_EQ(c.objective.window.begin, 0.0);
    EXPECT_EQ(c.objective.window.end, 9.0);
    EXPECT_TRUE(c.objective.window.end_open);
    std::vector<std::string> names, expected;
    for (const auto& k : c.constraints) names.push_back(k.name);
    for (const auto& k : defaults.constraints) {
      if (k.name != "max_torque") expected.push_back(k.name);
    }
    expected.push_back("max_sway");
    EXPECT_EQ(names, expected);
    const crane::ConstraintSpec& height = c.constraints.front();
    ASSERT_EQ(height.name, "final_height");
    EXPECT_EQ(height.bound, crane::Bound::kLower);
    EXPECT_EQ(height.limit, 1.5);
    EXPECT_EQ(height.margin, 0.05);
    EXPECT_EQ(height.scale, defaults.constraints.front().scale);  // not given: the kind's
    const crane::ConstraintSpec& sway = c.constraints.back();
    EXPECT_EQ(sway.functional.statistic, crane::Statistic::kMaxAbs);
    EXPECT_EQ(sway.functional.channel, "x_N");
    EXPECT_EQ(sway.functional.window.begin, 3.0);  // t_R of the model
    EXPECT_EQ(sway.functional.window.end, 9.0);
    EXPECT_FALSE(sway.functional.window.end_open);
    EXPECT_EQ(sway.bound, crane::Bound::kUpper);
    EXPECT_EQ(sway.limit, 30.0);
    EXPECT_EQ(sway.scale, 0.5);
    EXPECT_EQ(sway.unit, "m");  // the channel's
    EXPECT_EQ(sway.description, "load sway");
  }
  // What a study optimises on a model of this definition is the changed criteria.
  const auto model = m.crane->Build({.form = crane::BoomForm::kRigid});
  EXPECT_EQ(m.crane->Problem(*model).criteria.objective.channel, "rope_force");
}

// A crane kind registered at run time (as a program with its own crane would): a model file of
// that kind may have the kind's tables and not the onshore crane's, and the other way round.
// Its loader reads its own [widget] table and, to have a definition to return, the onshore
// crane's defaults.
void RegisterWidgetKind() {
  CraneKindEntry existing;
  if (FindCraneKind("test_widget", &existing)) return;
  RegisterCraneKind(
      {"test_widget", "a test kind with a [widget] table", {"widget"},
       [](const crane::ParameterTable& root, const rfe::BeamSpec* boom) {
         const auto widget = root.Subtable("widget", {"size"});
         (void)widget->Real("size", 1.0, crane::NumberRule::Positive("m"));
         return crane::onshore::LoadOnshoreCrane(root, boom);
       }});
}

TEST(ModelFile, TheRootTablesAreThoseOfTheKind) {
  RegisterWidgetKind();
  EXPECT_NO_THROW((void)LoadModelFromString("[crane]\nkind = \"test_widget\"\n[widget]\nsize = 2.0\n"));
  const auto what = [](const char* text) -> std::string {
    try {
      (void)LoadModelFromString(text);
    } catch (const InputError& e) {
      return e.what();
    }
    return "no error";
  };
  EXPECT_NE(what("[crane]\nkind = \"test_widget\"\n[load]\nmass = 1.0\n")
                .find("<string>:3:2: error: key 'load': expected a known top-level table, found "
                      "an unknown key"),
            std::string::npos);
  EXPECT_NE(what("[widget]\nsize = 2.0\n")
                .find("<string>:1:2: error: key 'widget': expected a known top-level table, found "
                      "an unknown key"),
            std::string::npos);
  EXPECT_NE(what("[crane]\nkind = \"test_widget\"\n[widget]\nsize = -2.0\n")
                .find("<string>:4:8: error: key 'widget.size': expected a positive number (m), "
                      "found -2.0"),
            std::string::npos);
  // Registering a taken name is a programming error.
  EXPECT_THROW(RegisterCraneKind({"onshore", "again", {}, [](const crane::ParameterTable& root,
                                                             const rfe::BeamSpec* boom) {
                                    return crane::onshore::LoadOnshoreCrane(root, boom);
                                  }}),
               std::invalid_argument);
}

// ---------------------------------------------------------------------------------------------
// Malformed inputs: each case is one problem, with the expected message fragment (position,
// key, expectation, found).

enum class Loader { kOnshore, kBeam };

struct BadCase {
  const char* name;
  const char* toml;
  const char* fragment;         // must appear in what()
  const char* hint = nullptr;   // must appear in the hint line, when set
  Loader loader = Loader::kOnshore;
};

// One valid section, for cases about other [boom] keys.
#define RFEKIT_TEST_SECTION "[[boom.section]]\nlength = 30.0\nEI = 1e9\nmass_per_length = 297.0\n"

const BadCase kBadCases[] = {
    {"UnknownKeyWithHint",
     "[boom]\nelements = 10\n[[boom.section]]\nlength = 30\nEI = 1e9\nmass_per_lenght = 297\n",
     "<string>:6:1: error: key 'boom.section[0].mass_per_lenght': expected a known key of "
     "[[boom.section]], found an unknown key",
     "did you mean 'mass_per_length'?"},
    {"UnknownTopLevelTable", "[bom]\nelements = 3\n",
     "<string>:1:2: error: key 'bom': expected a known top-level table, found an unknown key",
     "did you mean 'boom'?"},
    {"UnknownKeyCaseHint", "[lift]\nt_b = 9.0\n", "<string>:2:1: error: key 'lift.t_b'",
     "did you mean 't_B'?"},
    {"UnknownKeyFarFromAll", "[load]\ncolour = 1\n", "<string>:2:1: error: key 'load.colour'",
     "known keys: mass"},
    {"UnknownKeyInDriveSubtable", "[drive.torque]\nmaximum = 1.5\n",
     "<string>:2:1: error: key 'drive.torque.maximum'", "did you mean 'max'?"},
    {"StringForNumber", "[load]\nmass = \"ten\"\n",
     "<string>:2:8: error: key 'load.mass': expected a positive number (kg), found \"ten\" (a "
     "string)",
     "without quotes"},
    {"FloatForInteger", "[lift]\nn1 = 4.0\n",
     "<string>:2:6: error: key 'lift.n1': expected an integer >= 1 (start-up sub-intervals), "
     "found 4.0 (a floating-point number)",
     "write 4 without a decimal point"},
    {"BooleanExpected", "[lift]\nno_recontact = 1\n",
     "<string>:2:16: error: key 'lift.no_recontact': expected a boolean (true or false), found 1 "
     "(an integer)"},
    {"TableExpected", "boom = 5\n",
     "<string>:1:8: error: key 'boom': expected a table [boom], found 5 (an integer)"},
    {"MissingRequiredEI", "[[boom.section]]\nlength = 30.0\nmass_per_length = 297.0\n",
     "<string>:1:1: error: key 'boom.section[0].EI': expected a positive number (N m^2), found "
     "nothing: the key is required in [[boom.section]]"},
    {"MissingRequiredLengthOfSecondSection",
     "[[boom.section]]\nlength = 20.0\nEI = 1e9\nmass_per_length = 297.0\n"
     "[[boom.section]]\nEI = 1e9\nmass_per_length = 297.0\n",
     "<string>:5:1: error: key 'boom.section[1].length': expected a positive number (m), found "
     "nothing"},
    {"MissingSections", "[boom]\nelements = 20\n",
     "<string>:1:1: error: key 'boom.section': expected at least one [[boom.section]] table"},
    {"SectionWithSingleBrackets", "[boom.section]\nlength = 30.0\n",
     "<string>:1:1: error: key 'boom.section': expected an array of tables [[boom.section]], "
     "found a table",
     "double brackets"},
    {"NaN", "[load]\nmass = nan\n",
     "<string>:2:8: error: key 'load.mass': expected a positive number (kg), found nan (not a "
     "finite number)"},
    {"Infinity", "[deck]\nmean_level = -inf\n",
     "<string>:2:14: error: key 'deck.mean_level': expected a finite number (m), found -inf"},
    {"NegativeMass", "[load]\nmass = -10.0\n",
     "<string>:2:8: error: key 'load.mass': expected a positive number (kg), found -10.0"},
    {"NegativeMassPerLength",
     "[[boom.section]]\nlength = 30.0\nEI = 1e9\nmass_per_length = -297.0\n",
     "<string>:4:19: error: key 'boom.section[0].mass_per_length': expected a number >= 0 "
     "(kg/m), found -297.0"},
    {"ZeroLength", "[[boom.section]]\nlength = 0\nEI = 1e9\nmass_per_length = 297.0\n",
     "<string>:2:10: error: key 'boom.section[0].length': expected a positive number (m), "
     "found 0"},
    {"NegativeEI",
     "[[boom.section]]\nlength = 30.0\nEI = 1e9\nmass_per_length = 297.0\n"
     "[[boom.section]]\nlength = 5.0\nEI = -3.0e8\nmass_per_length = 297.0\n",
     "<string>:7:6: error: key 'boom.section[1].EI': expected a positive number (N m^2), found "
     "-3.0e8"},
    {"ZeroRopeEA", "[hoist_rope]\nEA = 0.0\n",
     "<string>:2:6: error: key 'hoist_rope.EA': expected a positive number (N), found 0.0"},
    {"PhaseTimesUnordered", "[lift]\nt_R = 7.0\n",
     "<string>:2:7: error: key 'lift.t_R': expected phase times t_A < t_R < t_H < t_B (s), "
     "found t_R = 7 s, t_H = 6 s"},
    {"PhaseTimesEqual", "[lift]\nt_H = 6.0\nt_B = 6.0\n",
     "<string>:3:7: error: key 'lift.t_B': expected phase times t_A < t_R < t_H < t_B (s), "
     "found t_H = 6 s, t_B = 6 s"},
    {"N1BelowOne", "[lift]\nn1 = 0\n",
     "<string>:2:6: error: key 'lift.n1': expected an integer >= 1 (start-up sub-intervals), "
     "found 0"},
    {"WrongInitialLength", "[drive.torque]\ninitial = [0.1, 0.2]\n",
     "<string>:2:11: error: key 'drive.torque.initial': expected n1 + n2 + 1 = 8 nodal values "
     "(units of m_N g r_b), found 2 values"},
    {"DefaultInitialDoesNotFitN1", "[lift]\nn1 = 5\n",
     "<string>:2:6: error: key 'lift.n1': expected n1 + n2 + 1 = 9 nodal values (units of m_N "
     "g r_b) in drive.torque.initial, found the default list of 8 values",
     "give [drive.torque] initial with 9 values"},
    {"EmptyAccelerationInitial", "[drive.acceleration]\ninitial = []\n",
     "<string>:2:11: error: key 'drive.acceleration.initial': expected n1 + n2 + 1 = 8 nodal "
     "values (rad/s^2), found 0 values"},
    {"MinNotBelowMax", "[drive.torque]\nmin = 1.0\nmax = 1.0\n",
     "<string>:3:7: error: key 'drive.torque.max': expected max > min (units of m_N g r_b), "
     "found min = 1, max = 1"},
    {"InitialOutsideBounds",
     "[drive.torque]\ninitial = [0.05, 0.05, 1.0, 1.0, 2.5, 0.9, 0.8, 0.7]\n",
     "<string>:2:34: error: key 'drive.torque.initial[4]': expected a value in [min, max] = "
     "[0, 1.8] (units of m_N g r_b), found 2.5"},
    {"InitialNotANumber", "[drive.torque]\ninitial = [0.05, \"x\", 1.0]\n",
     "<string>:2:18: error: key 'drive.torque.initial[1]': expected a finite number (units of "
     "m_N g r_b), found \"x\" (a string)"},
    {"DampingRatioOne", "[boom]\ndamping_ratio = 1.0\n" RFEKIT_TEST_SECTION,
     "<string>:2:17: error: key 'boom.damping_ratio': expected a number in [0, 1) "
     "(dimensionless)"},
    {"DtZero", "[integration]\ndt = 0.0\n",
     "<string>:2:6: error: key 'integration.dt': expected a number in (0, 9] (s) (0 < dt <= "
     "t_B - t_A), found 0.0"},
    {"DtLongerThanLift", "[integration]\ndt = 10.0\n",
     "<string>:2:6: error: key 'integration.dt': expected a number in (0, 9] (s)"},
    {"OutputDtBelowDt", "[integration]\ndt = 0.002\noutput_dt = 0.001\n",
     "<string>:3:13: error: key 'integration.output_dt': expected a number >= 0.002 (s) "
     "(output_dt >= dt), found 0.001"},
    {"DefaultOutputDtBelowDt", "[integration]\ndt = 0.05\n",
     "<string>:2:6: error: key 'integration.dt': expected output_dt >= dt = 0.05 s, found "
     "output_dt = 0.01 s"},
    {"PointMassBeyondTip",
     "[[boom.section]]\nlength = 30.0\nEI = 1e9\nmass_per_length = 297.0\n"
     "[[boom.point_mass]]\nposition = 31.0\nmass = 500.0\n",
     "<string>:6:12: error: key 'boom.point_mass[0].position': expected a number in [0, 30] (m) "
     "(from the foot; the boom is 30 m long), found 31.0"},
    {"ElementsFewerThanSections",
     "[boom]\nelements = 1\n[[boom.section]]\nlength = 20.0\nEI = 1e9\nmass_per_length = 1\n"
     "[[boom.section]]\nlength = 10.0\nEI = 1e9\nmass_per_length = 1\n",
     "<string>:2:12: error: key 'boom.elements': expected an integer >= the number of sections, "
     "2"},
    {"SectionElementsZero",
     "[[boom.section]]\nlength = 30.0\nEI = 1e9\nmass_per_length = 297.0\nelements = 0\n",
     "<string>:5:12: error: key 'boom.section[0].elements': expected an integer >= 1 (segments "
     "of this section), found 0"},
    {"BothDampings",
     "[boom]\ndamping_ratio = 0.02\nsde_damping_time = 0.001\n[[boom.section]]\nlength = 30.0\n"
     "EI = 1e9\nmass_per_length = 297.0\n",
     "<string>:3:20: error: key 'boom.sde_damping_time': expected at most one of damping_ratio "
     "and sde_damping_time, found both"},
    {"BadInterpolation", "[drive.torque]\ninterpolation = \"splin\"\n",
     "<string>:2:17: error: key 'drive.torque.interpolation': expected one of \"linear\", "
     "\"spline\", found \"splin\" (a string)",
     "did you mean 'spline'?"},
    {"PointOfOneValue", "[luffing_rope]\nanchor = [1.0]\n",
     "<string>:2:10: error: key 'luffing_rope.anchor': expected a point [x, y] of two finite "
     "numbers (m), found an array of 1 value"},
    {"Phi0Above90", "[crane]\nphi0 = 95.0\n",
     "<string>:2:8: error: key 'crane.phi0': expected a number in (0, 90) (degrees)"},
    {"AnchorOnBoomLine", "[luffing_rope]\nanchor = [-5.0, -8.660254037844386]\n",
     "<string>:2:10: error: key 'luffing_rope.anchor': expected a luffing-rope anchor above the "
     "boom line, with a moment arm about the foot pin > 0.3 m at phi0 = 60 deg, found anchor "
     "[-5, -8.660254037844386] m with moment arm"},
    {"AnchorBelowBoomLine", "[luffing_rope]\nanchor = [20.0, 0.0]\n",
     "it lies below the boom line, so a tension-only rope would pull the boom down"},
    {"DeckAboveTip", "[deck]\nmean_level = 25.5\n",
     "<string>:2:14: error: key 'deck.mean_level': expected a deck crest mean_level + "
     "heave_amplitude below the boom tip height L sin(phi0) = 25.9808 m at phi0 = 60 deg, found "
     "mean_level + heave_amplitude = 26.5 m"},
    {"DrumAtTip", "[winch]\ndrum = [15.0, 25.98076211353316]\n",
     "<string>:2:8: error: key 'winch.drum': expected a drum away from the boom tip"},
    {"YMinAboveTip", "[lift]\ny_min = 30.0\n",
     "<string>:2:9: error: key 'lift.y_min': expected a target height below the boom tip"},
    {"TrapezoidTooSteep", "[drive.acceleration]\nrope_speed = 5.0\n",
     "<string>:2:14: error: key 'drive.acceleration.rope_speed': expected a rope speed whose "
     "trapezoid drum accelerations"},
    {"UnknownKind", "[crane]\nkind = \"offshore\"\n",
     "<string>:2:8: error: key 'crane.kind': expected one of \"onshore\"", "did you mean 'onshore'?"},
    {"KindNotAString", "[crane]\nkind = 3\n",
     "<string>:2:8: error: key 'crane.kind': expected one of \"onshore\"", nullptr},
    {"CraneNotATable", "crane = \"onshore\"\n",
     "<string>:1:9: error: key 'crane': expected a table [crane], found \"onshore\" (a string)"},
    {"ObjectiveUnknownChannel", "[objective]\nfunctional = \"max\"\nchannel = \"rope_forc\"\n",
     "<string>:3:11: error: key 'objective.channel': expected an output channel of the onshore "
     "crane (phi, ",
     "did you mean 'rope_force'?"},
    {"ObjectiveUnknownFunctional", "[objective]\nfunctional = \"maximum\"\nchannel = \"y_N\"\n",
     "<string>:2:14: error: key 'objective.functional': expected one of \"max\", \"min\", "
     "\"max_abs\", \"value_at\", \"abs_value_at\", \"rms\", \"integral\", found \"maximum\" (a "
     "string)",
     "did you mean 'max'?"},
    {"ObjectiveWithoutFunctional", "[objective]\nchannel = \"rope_force\"\n",
     "<string>:1:1: error: key 'objective.functional': expected one of "},
    {"ObjectiveWindowForValueAt",
     "[objective]\nfunctional = \"value_at\"\nchannel = \"y_N\"\nwindow = \"[t_A, t_B]\"\n",
     "<string>:4:10: error: key 'objective.window': expected no window for value_at (give at), "
     "found a window"},
    {"ObjectiveUnknownNamedTime",
     "[objective]\nfunctional = \"max\"\nchannel = \"y_N\"\nwindow = \"[t_A, t_Q]\"\n",
     "<string>:4:10: error: key 'objective.window': expected an interval \"[from, to]\" or "
     "\"[from, to)\" of times in s or named times of the crane (t_A, t_R, t_H, t_B), found "
     "\"[t_A, t_Q]\" (a string)",
     "'t_Q' is neither a number nor a named time"},
    {"NewConstraintWithoutBound",
     "[[constraint]]\nname = \"max_sway\"\nfunctional = \"max_abs\"\nchannel = \"x_N\"\n",
     "<string>:1:1: error: key 'constraint[0].max': expected a bound max = ... or min = ... for a "
     "new constraint, found nothing"},
    {"NewConstraintWithoutFunctional", "[[constraint]]\nname = \"max_sway\"\nmax = 1.0\n",
     "<string>:1:1: error: key 'constraint[0].functional': expected a functional and channel for "
     "a new constraint (the onshore crane's own constraints: final_height, final_rope_speed, "
     "max_torque, min_torque), found nothing"},
    {"DisablingAnUnknownConstraint", "[[constraint]]\nname = \"final_heigth\"\nenabled = false\n",
     "<string>:2:8: error: key 'constraint[0].name': expected the name of one of the crane's "
     "constraints to disable (final_height, final_rope_speed, max_torque, min_torque), found "
     "\"final_heigth\"",
     "did you mean 'final_height'?"},
    {"ConstraintWithBothBounds", "[[constraint]]\nname = \"final_height\"\nmin = 1.0\nmax = 2.0\n",
     "<string>:3:7: error: key 'constraint[0].min': expected one of max (value <= max) and min "
     "(value >= min), found both"},
    {"ConstraintNamedTwice",
     "[[constraint]]\nname = \"final_height\"\nmin = 1.0\n[[constraint]]\nname = \"final_height\"\n"
     "min = 2.0\n",
     "<string>:5:8: error: key 'constraint[1].name': expected a name not used by another "
     "[[constraint]], found \"final_height\""},
    {"ConstraintZeroScale", "[[constraint]]\nname = \"final_height\"\nscale = 0.0\n",
     "<string>:3:9: error: key 'constraint[0].scale': expected a positive number (unit of the "
     "value), found 0.0"},
    {"ConstraintUnknownKey", "[[constraint]]\nname = \"final_height\"\ncolour = 1\n",
     "<string>:3:1: error: key 'constraint[0].colour': expected a known key of [[constraint]], "
     "found an unknown key",
     "known keys: name, functional"},
    {"SyntaxError", "[load]\nmass = = 3\n",
     "<string>:2:8: error: invalid TOML: Error while parsing"},
    {"SyntaxDuplicateKey", "[load]\nmass = 1.0\nmass = 2.0\n",
     "<string>:3:8: error: invalid TOML: Error while parsing key-value pair: cannot redefine "
     "existing floating-point 'mass'"},
    {"SyntaxUnterminatedString", "[crane]\nname = \"onshore\n",
     "<string>:2:16: error: invalid TOML: Error while parsing string"},
    {"BeamFileWithoutBoom", "[load]\nmass = 1.0\n",
     "<string>:1:1: error: key 'boom': expected a [boom] table with at least one "
     "[[boom.section]], found no [boom] table in the file",
     nullptr, Loader::kBeam},
    {"BeamFileUnknownTable", "[bom]\n" RFEKIT_TEST_SECTION,
     "<string>:1:2: error: key 'bom'", "did you mean 'boom'?", Loader::kBeam},
    // The damping models (docs/model-files.md [boom], docs/rfe-model.md sec. 12).
    {"DampingModelMisspelt", "[boom]\ndamping_model = \"modall\"\n" RFEKIT_TEST_SECTION,
     "<string>:2:17: error: key 'boom.damping_model': expected one of \"stiffness\", \"modal\", "
     "\"rayleigh\", found \"modall\" (a string)",
     "did you mean 'modal'?"},
    {"ModalWithoutRatios",
     "[boom]\ndamping_model = \"modal\"\nhigher_mode_damping_ratio = 0.05\n" RFEKIT_TEST_SECTION,
     "<string>:1:1: error: key 'boom.modal_damping_ratios': expected the damping ratios of the "
     "lowest clamped modes, e.g. [0.02, 0.02, 0.03], with damping_model = \"modal\", found "
     "nothing"},
    {"ModalWithoutBound",
     "[boom]\ndamping_model = \"modal\"\nmodal_damping_ratios = [0.02]\n" RFEKIT_TEST_SECTION,
     "<string>:1:1: error: key 'boom.higher_mode_damping_ratio': expected the bound on the "
     "damping ratio of every higher clamped mode"},
    {"ModalRatioOutOfRange",
     "[boom]\ndamping_model = \"modal\"\nmodal_damping_ratios = [0.02, 1.5]\n"
     "higher_mode_damping_ratio = 0.05\n" RFEKIT_TEST_SECTION,
     "<string>:3:31: error: key 'boom.modal_damping_ratios[1]': expected a number in [0, 1) "
     "(dimensionless) (a modal damping ratio), found 1.5"},
    {"ModalBoundOutOfRange",
     "[boom]\ndamping_model = \"modal\"\nmodal_damping_ratios = [0.02]\n"
     "higher_mode_damping_ratio = -0.05\n" RFEKIT_TEST_SECTION,
     "<string>:4:29: error: key 'boom.higher_mode_damping_ratio': expected a number in [0, 1)"},
    {"ModalRatiosEmpty",
     "[boom]\ndamping_model = \"modal\"\nmodal_damping_ratios = []\n"
     "higher_mode_damping_ratio = 0.05\n" RFEKIT_TEST_SECTION,
     "<string>:3:24: error: key 'boom.modal_damping_ratios': expected at least one damping ratio "
     "(of clamped mode 1), found an empty array"},
    {"ModalMoreRatiosThanModes",
     "[boom]\nelements = 2\ndamping_model = \"modal\"\nmodal_damping_ratios = [0.02, 0.02, 0.03]\n"
     "higher_mode_damping_ratio = 0.05\n" RFEKIT_TEST_SECTION,
     "<string>:4:24: error: key 'boom.modal_damping_ratios': expected a damping model that the "
     "boom's clamped modes allow, found boom.modal_damping_ratios must list between 1 and n = 2 "
     "ratios (one per clamped mode), got 3"},
    {"StiffnessKeyWithModal",
     "[boom]\ndamping_model = \"modal\"\ndamping_ratio = 0.02\nmodal_damping_ratios = [0.02]\n"
     "higher_mode_damping_ratio = 0.05\n" RFEKIT_TEST_SECTION,
     "<string>:3:17: error: key 'boom.damping_ratio': expected only the keys of damping_model = "
     "\"modal\" (modal_damping_ratios, higher_mode_damping_ratio), found damping_ratio, a key of "
     "damping_model = \"stiffness\"",
     "set damping_model = \"stiffness\" or remove damping_ratio"},
    {"ModalKeyWithTheDefaultModel", "[boom]\nmodal_damping_ratios = [0.02]\n" RFEKIT_TEST_SECTION,
     "<string>:2:24: error: key 'boom.modal_damping_ratios': expected only the keys of "
     "damping_model = \"stiffness\" (damping_ratio, sde_damping_time), found modal_damping_ratios, "
     "a key of damping_model = \"modal\""},
    {"RayleighModesUnordered",
     "[boom]\ndamping_model = \"rayleigh\"\nrayleigh_modes = [3, 1]\n"
     "rayleigh_damping_ratios = [0.02, 0.02]\n" RFEKIT_TEST_SECTION,
     "<string>:3:18: error: key 'boom.rayleigh_modes': expected two clamped mode numbers [i, j], "
     "integers 1 <= i < j, found [3, 1]"},
    {"RayleighModeNotAnInteger",
     "[boom]\ndamping_model = \"rayleigh\"\nrayleigh_modes = [1.0, 3]\n"
     "rayleigh_damping_ratios = [0.02, 0.02]\n" RFEKIT_TEST_SECTION,
     "<string>:3:19: error: key 'boom.rayleigh_modes[0]': expected a clamped mode number, an "
     "integer in [1, 100000], found 1.0"},
    {"RayleighOneRatio",
     "[boom]\ndamping_model = \"rayleigh\"\nrayleigh_modes = [1, 3]\n"
     "rayleigh_damping_ratios = [0.02]\n" RFEKIT_TEST_SECTION,
     "<string>:4:27: error: key 'boom.rayleigh_damping_ratios': expected two damping ratios, one "
     "per rayleigh_modes entry, found 1 value"},
    {"RayleighModeBeyondTheElements",
     "[boom]\nelements = 4\ndamping_model = \"rayleigh\"\nrayleigh_modes = [1, 9]\n"
     "rayleigh_damping_ratios = [0.02, 0.02]\n" RFEKIT_TEST_SECTION,
     "<string>:4:18: error: key 'boom.rayleigh_modes': expected a damping model that the boom's "
     "clamped modes allow, found boom.rayleigh_modes must be two clamped modes i < j in [1, n = "
     "4], got [1, 9]"},
    {"RayleighNeedsANegativeCoefficient",
     "[boom]\ndamping_model = \"rayleigh\"\nrayleigh_modes = [1, 2]\n"
     "rayleigh_damping_ratios = [0.3, 0.01]\n" RFEKIT_TEST_SECTION,
     "<string>:4:27: error: key 'boom.rayleigh_damping_ratios': expected a damping model that the "
     "boom's clamped modes allow, found boom.rayleigh_damping_ratios [0.3, 0.01] of modes 1 and "
     "2"},
};

class BadModel : public ::testing::TestWithParam<BadCase> {};

TEST_P(BadModel, ThrowsInputErrorWithPositionKeyAndExpectation) {
  const BadCase& c = GetParam();
  try {
    if (c.loader == Loader::kBeam) {
      (void)LoadBeamSpecFromString(c.toml);
    } else {
      (void)LoadModelFromString(c.toml);
    }
    FAIL() << "no error for:\n" << c.toml;
  } catch (const InputError& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find(c.fragment), std::string::npos)
        << "message:  " << what << "\nexpected: " << c.fragment;
    if (c.hint != nullptr) {
      EXPECT_NE(e.hint().find(c.hint), std::string::npos) << "hint: " << e.hint();
      EXPECT_NE(what.find("\n  hint: "), std::string::npos) << what;
    }
    const std::string first_line = what.substr(0, what.find("\n  hint: "));
    EXPECT_EQ(first_line.find('\n'), std::string::npos) << "one line, plus the hint: " << what;
  }
}

INSTANTIATE_TEST_SUITE_P(ModelFile, BadModel, ::testing::ValuesIn(kBadCases),
                         [](const auto& test_info) { return std::string(test_info.param.name); });

// The same checks from files, one problem each under tests/data/bad/: the message names the file.
struct BadFile {
  const char* file;
  const char* fragment;  // after "<path>:"
};

const BadFile kBadFiles[] = {
    {"unknown_key_with_hint.toml",
     "6:1: error: key 'boom.section[0].mass_per_lenght': expected a known key of [[boom.section]]"},
    {"missing_section_ei.toml",
     "3:1: error: key 'boom.section[0].EI': expected a positive number (N m^2), found nothing"},
    {"syntax_error.toml", "3:8: error: invalid TOML:"},
    {"nan_load_mass.toml", "2:8: error: key 'load.mass': expected a positive number (kg), "
                           "found nan"},
    {"negative_load_mass.toml", "2:8: error: key 'load.mass': expected a positive number (kg), "
                                "found -10000.0"},
    {"phase_times_unordered.toml", "4:7: error: key 'lift.t_H': expected phase times t_A < t_R "
                                   "< t_H < t_B (s), found t_R = 3 s, t_H = 2 s"},
    {"wrong_initial_length.toml",
     "2:11: error: key 'drive.torque.initial': expected n1 + n2 + 1 = 8 nodal values"},
    {"anchor_on_boom_line.toml",
     "2:10: error: key 'luffing_rope.anchor': expected a luffing-rope anchor above the boom line"},
    {"deck_above_tip.toml", "2:14: error: key 'deck.mean_level': expected a deck crest"},
    {"float_elements.toml",
     "2:12: error: key 'boom.elements': expected an integer >= 1 (segments over the whole boom), "
     "found 60.0 (a floating-point number)"},
};

class BadModelFile : public ::testing::TestWithParam<BadFile> {};

TEST_P(BadModelFile, NamesTheFileLineAndKey) {
  const std::filesystem::path path = kDataDir / "bad" / GetParam().file;
  ASSERT_TRUE(std::filesystem::exists(path)) << path;
  try {
    (void)LoadModel(path);
    FAIL() << "no error for " << path;
  } catch (const InputError& e) {
    const std::string expected = path.string() + ":" + GetParam().fragment;
    EXPECT_NE(std::string(e.what()).find(expected), std::string::npos)
        << "message:  " << e.what() << "\nexpected: " << expected;
    EXPECT_EQ(e.file(), path.string());
  }
}

INSTANTIATE_TEST_SUITE_P(ModelFile, BadModelFile, ::testing::ValuesIn(kBadFiles),
                         [](const auto& test_info) {
                           std::string n = test_info.param.file;
                           n = n.substr(0, n.find('.'));
                           for (char& ch : n) ch = ch == '_' ? 'X' : ch;
                           return n;
                         });

TEST(ModelFile, MissingFileIsAnInputError) {
  try {
    (void)LoadModel(kDataDir / "bad" / "no_such_file.toml");
    FAIL();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("no_such_file.toml: error: expected a readable file, "
                                         "found no such file"),
              std::string::npos)
        << e.what();
  }
}

TEST(ModelFile, ErrorFieldsAreFilledSeparately) {
  try {
    (void)LoadModelFromString("[load]\nmass = -2.0\n", "my.toml");
    FAIL();
  } catch (const InputError& e) {
    EXPECT_EQ(e.file(), "my.toml");
    EXPECT_EQ(e.line(), 2);
    EXPECT_EQ(e.column(), 8);
    EXPECT_EQ(e.key(), "load.mass");
    EXPECT_EQ(e.expected(), "a positive number (kg)");
    EXPECT_EQ(e.found(), "-2.0");
    EXPECT_TRUE(e.hint().empty());
    EXPECT_STREQ(e.what(), "my.toml:2:8: error: key 'load.mass': expected a positive number "
                           "(kg), found -2.0");
  }
}

// ---------------------------------------------------------------------------------------------
// The message helpers.

TEST(InputError, FormatsLocationKeyExpectationFoundAndHint) {
  const InputError e("f.toml", 3, 7, "boom.section[1].EI", "a positive number (N m^2)", "-3.0e8",
                     "did you mean 'EI'?");
  EXPECT_STREQ(e.what(), "f.toml:3:7: error: key 'boom.section[1].EI': expected a positive "
                         "number (N m^2), found -3.0e8\n  hint: did you mean 'EI'?");
  const InputError s = InputError::Syntax("g.toml", 2, 4, "invalid TOML: x");
  EXPECT_STREQ(s.what(), "g.toml:2:4: error: invalid TOML: x");
  EXPECT_TRUE(s.is_syntax_error());
  const InputError nowhere("h.csv", 0, 0, "", "a readable file", "no such file");
  EXPECT_STREQ(nowhere.what(), "h.csv: error: expected a readable file, found no such file");
}

TEST(InputError, EditDistanceIsLevenshteinIgnoringCase) {
  EXPECT_EQ(EditDistance("kitten", "sitting"), 3);  // the textbook example
  EXPECT_EQ(EditDistance("", "abc"), 3);
  EXPECT_EQ(EditDistance("EI", "ei"), 0);
  EXPECT_EQ(EditDistance("mass_per_lenght", "mass_per_length"), 2);
}

TEST(InputError, NumbersAreWrittenTheWayTomlWritesThem) {
  EXPECT_EQ(FormatNumber(0.05), "0.05");
  EXPECT_EQ(FormatNumber(-3e8), "-3e8");
  EXPECT_EQ(FormatNumber(1e-5), "1e-5");
  EXPECT_EQ(FormatFloatLiteral(-3e8), "-3.0e8");
  EXPECT_EQ(FormatFloatLiteral(60.0), "60.0");
  EXPECT_EQ(FormatFloatLiteral(1.25), "1.25");
  EXPECT_EQ(FormatFloatLiteral(2.5e-7), "2.5e-7");
}

}  // namespace
}  // namespace rfekit::io
