// Changing one value of a model file's text (tools/io/model_edit.h): the edited text keeps every
// other byte, reads back the value, and a bad key or value fails with the model file's messages.

#include "tools/io/model_edit.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <fstream>
#include <sstream>

#include "crane/onshore/onshore_crane.h"
#include "tools/io/input_error.h"
#include "tools/io/model_file.h"

namespace rfekit::io {
namespace {

const char* const kText =
    "# a boom and a load\n"
    "[boom]\n"
    "elements = 10  # sdes\n"
    "[[boom.section]]\n"
    "length = 10.0\n"
    "EI = 3.0e8\n"
    "[[boom.section]]\n"
    "length = 5.0\n"
    "EI = 1.5e8 # the tip\n"
    "[load]\n"
    "mass = 6000.0 # kg, é\n";

TEST(ModelEdit, ReplacesOnlyTheValue) {
  const std::string edited = WithModelValue(kText, "m.toml", "load.mass", 7000.0);
  std::string expected = kText;
  expected.replace(expected.find("6000.0"), 6, "7000.0");
  EXPECT_EQ(edited, expected);
  const std::string element = WithModelValue(kText, "m.toml", "boom.section[1].EI", 2.5e8);
  expected = kText;
  expected.replace(expected.find("1.5e8"), 5, "2.5e8");
  EXPECT_EQ(element, expected);
  const std::string integer = WithModelValue(kText, "m.toml", "boom.elements", std::int64_t{40});
  EXPECT_NE(integer.find("elements = 40  # sdes\n"), std::string::npos);
}

TEST(ModelEdit, RealsReadBackToTheSameDouble) {
  for (const double x : {0.1, 1.0 / 3.0, 6000.0, 1e-300, 123456789.123456789, -2.5e8}) {
    const std::string edited = WithModelValue(kText, "m.toml", "load.mass", x);
    const std::size_t at = edited.find("mass = ") + 7;
    const double back = std::stod(edited.substr(at, edited.find(' ', at) - at));
    EXPECT_EQ(back, x) << edited.substr(at, 30);
  }
}

TEST(ModelEdit, AddsAKeyTheFileLeavesOut) {
  // After the table's header line, so the rest keeps its line numbers but one.
  const std::string edited = WithModelValue(kText, "m.toml", "load.rope_length", 12.5);
  EXPECT_NE(edited.find("[load]\nrope_length = 12.5\nmass = 6000.0"), std::string::npos) << edited;
  const std::string element = WithModelValue(kText, "m.toml", "boom.section[0].mass_per_length",
                                             std::int64_t{300});
  EXPECT_NE(element.find("[[boom.section]]\nmass_per_length = 300\nlength = 10.0"),
            std::string::npos);
  // A top-level key at the top; a table the file lacks as a new table at the end.
  EXPECT_EQ(WithModelValue(kText, "m.toml", "title", std::string("a \"b\"")).rfind("title = \"a \\\"b\\\"\"\n", 0), 0u);
  const std::string table = WithModelValue(kText, "m.toml", "deck.amplitude", 0.5);
  EXPECT_EQ(table.substr(table.size() - 24), "\n[deck]\namplitude = 0.5\n");
}

TEST(ModelEdit, BadKeysNameTheKeyAndWhatIsExpected) {
  auto message = [](std::string_view key) {
    try {
      WithModelValue(kText, "m.toml", key, 1.0);
    } catch (const InputError& e) {
      EXPECT_EQ(e.file(), "m.toml");
      EXPECT_EQ(e.key(), std::string(key));
      return std::string(e.what());
    }
    ADD_FAILURE() << key << " was accepted";
    return std::string();
  };
  EXPECT_NE(message("load..mass").find("an empty part"), std::string::npos);
  EXPECT_NE(message("load.mass[0]").find("no index on its last part"), std::string::npos);
  EXPECT_NE(message("boom.section[2].EI").find("an index below 2"), std::string::npos);
  EXPECT_NE(message("boom.section[1]x").find("after ']'"), std::string::npos);
  EXPECT_NE(message("load").find("a key that names a value"), std::string::npos);
  EXPECT_NE(message("boom.section").find("found an array of tables"), std::string::npos);
  EXPECT_NE(message("load.mass.x").find("a table at 'load.mass'"), std::string::npos);
  EXPECT_NE(message("lo ad.mass").find("the character ' '"), std::string::npos);
  EXPECT_NE(message("boom.section[1].q.x").find("a table 'boom.section[1].q'") ,
            std::string::npos);
}

TEST(ModelEdit, InlineAndDottedTablesAreRefusedNotBroken) {
  const char* const text = "[load]\npoint = { x = 1.0 }\nrope.length = 3.0\n";
  EXPECT_NE(WithModelValue(text, "m.toml", "load.point.x", 2.0).find("{ x = 2.0 }"),
            std::string::npos);
  EXPECT_THROW(WithModelValue(text, "m.toml", "load.point.y", 2.0), InputError);
  EXPECT_NE(WithModelValue(text, "m.toml", "load.rope.length", 4.0).find("rope.length = 4.0"),
            std::string::npos);
  EXPECT_THROW(WithModelValue(text, "m.toml", "load.rope.stiffness", 4.0), InputError);
}

// The edit of a real model file loads, changes what it should, and a bad value fails with the
// model file's own message at the edited line.
TEST(ModelEdit, TheEditedExampleLoadsAndIsValidatedAsAFile) {
  std::ifstream in(std::string(RFEKIT_SOURCE_DIR) + "/examples/onshore.toml");
  std::stringstream buffer;
  buffer << in.rdbuf();
  const std::string text = buffer.str();
  const LoadedModel base = LoadModelFromString(text, "onshore.toml");
  const LoadedModel heavier =
      LoadModelFromString(WithModelValue(text, "onshore.toml", "load.mass", 7000.0),
                          "onshore.toml");
  const auto& a = dynamic_cast<const crane::onshore::OnshoreCrane&>(*base.crane);
  const auto& b = dynamic_cast<const crane::onshore::OnshoreCrane&>(*heavier.crane);
  EXPECT_NE(a.Params().load.mass, 7000.0);
  EXPECT_EQ(b.Params().load.mass, 7000.0);
  try {
    LoadModelFromString(WithModelValue(text, "onshore.toml", "load.mass", -1.0), "onshore.toml");
    ADD_FAILURE() << "a negative mass was accepted";
  } catch (const InputError& e) {
    EXPECT_EQ(e.key(), "load.mass");
    const std::size_t line = 1 + std::count(text.begin(), text.begin() + text.find("\n[load]\nmass") + 8, '\n');
    EXPECT_EQ(e.line(), static_cast<int>(line));
  }
}

}  // namespace
}  // namespace rfekit::io
