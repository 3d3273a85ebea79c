// Drive CSV files: good files in all allowed shapes, and every bad one with file:line:column.

#include "tools/io/drive_csv.h"

#include <filesystem>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "optim/uniform_layout.h"
#include "tools/io/drive_input.h"
#include "tools/io/input_error.h"

namespace rfekit::io {
namespace {

const std::filesystem::path kDataDir = RFEKIT_TEST_DATA_DIR;

TEST(DriveCsv, ReadsAGoodFileWithCommentsAndBlankLines) {
  const DriveCsv d = ReadDriveCsv(kDataDir / "drive_good.csv");
  EXPECT_EQ(d.t, (std::vector<double>{0.0, 1.125, 2.25, 9.0}));
  ASSERT_EQ(d.columns.size(), 1u);
  EXPECT_EQ(d.columns[0].name, "value");
  EXPECT_EQ(d.columns[0].value, (std::vector<double>{0.05, 0.05, 1.0, 0.7}));
  EXPECT_EQ(d.header_line, 2);
  EXPECT_TRUE(d.kind.empty());  // no "# kind:" line
  EXPECT_TRUE(d.variant.empty());
  EXPECT_EQ(d.line, (std::vector<int>{3, 5, 6, 7}));
  EXPECT_EQ(d.source, (kDataDir / "drive_good.csv").string());
}

TEST(DriveCsv, ColumnsInEitherOrderWithSpacesCrlfAndExponents) {
  const DriveCsv d =
      ReadDriveCsvFromString("value , t\r\n  1.5e-1 ,0\r\n# mid comment\r\n-2, 3.5 \r\n");
  EXPECT_EQ(d.t, (std::vector<double>{0.0, 3.5}));
  EXPECT_EQ(d.columns[0].value, (std::vector<double>{0.15, -2.0}));
  EXPECT_EQ(d.columns[0].header_column, 1);
}

TEST(DriveCsv, NoTrailingNewlineIsFine) {
  const DriveCsv d = ReadDriveCsvFromString("t,value\n0,1\n1,2");
  EXPECT_EQ(d.t.size(), 2u);
  EXPECT_EQ(d.columns[0].value[1], 2.0);
}

struct BadCsv {
  const char* name;
  const char* text;
  const char* fragment;
  const char* hint = nullptr;
};

const BadCsv kBadCsv[] = {
    {"MisspeltColumn", "t,val\n0,1\n1,2\n",
     "d.csv:1:3: error: expected a header with exactly the columns 't' (s) and 'value', found "
     "column 'val'",
     "did you mean 'value'?"},
    {"MissingColumn", "t\n0\n1\n",
     "d.csv:1:1: error: expected a header with exactly the columns 't' (s) and 'value', found "
     "no column 'value'"},
    {"ExtraColumn", "t,value,speed\n0,1,2\n", "d.csv:1:9: error: expected a header with exactly "
                                              "the columns 't' (s) and 'value', found column "
                                              "'speed'"},
    {"DuplicateColumn", "t,t\n", "d.csv:1:3: error: expected a header with exactly the columns "
                                 "'t' (s) and 'value', found column 't' twice"},
    {"NonNumericCell", "t,value\n0,1\n1,abc\n",
     "d.csv:3:3: error: expected a finite number in column value, found 'abc'"},
    {"PartlyNumericCell", "t,value\n0,1\n1.5s,2\n",
     "d.csv:3:1: error: expected a finite number in column t (s), found '1.5s'"},
    {"EmptyCell", "t,value\n0,1\n1,\n",
     "d.csv:3:3: error: expected a finite number in column value, found an empty cell"},
    {"NaN", "t,value\n0,nan\n1,2\n",
     "d.csv:2:3: error: expected a finite number in column value, found 'nan' (not a finite "
     "number)"},
    {"Inf", "t,value\n0,1\ninf,2\n",
     "d.csv:3:1: error: expected a finite number in column t (s), found 'inf'"},
    {"Overflow", "t,value\n0,1\n1,1e999\n", "d.csv:3:3: error: expected a finite number in "
                                           "column value, found '1e999'"},
    {"TimeNotIncreasing", "t,value\n0,1\n2,2\n2,3\n",
     "d.csv:4:1: error: expected t strictly increasing, > 2 s (the previous row, line 3), found "
     "2"},
    {"TimeDecreasing", "value,t\n1,0\n2,5\n3,4\n",
     "d.csv:4:3: error: expected t strictly increasing, > 5 s"},
    {"OneRow", "t,value\n0,1\n", "d.csv:2:1: error: expected at least 2 rows (t, value), found 1 row"},
    {"HeaderOnly", "# comment\nt,value\n\n", "d.csv:2:1: error: expected at least 2 rows (t, "
                                             "value), found 0 rows"},
    {"Empty", "", "d.csv:1:1: error: expected a header 't,value' and at least 2 rows, found no "
                  "header"},
    {"ThreeCells", "t,value\n0,1,2\n", "d.csv:2:4: error: expected 2 cells (t, value) per row, "
                                       "found 3 cells"},
    {"OneCell", "t,value\n0\n", "d.csv:2:2: error: expected 2 cells (t, value) per row, found 1 "
                                "cell"},
    {"SemicolonSeparated", "t;value\n0;1\n",
     "d.csv:1:1: error: expected a header with exactly the columns 't' (s) and 'value', found "
     "column 't;value'"},
};

class BadDriveCsv : public ::testing::TestWithParam<BadCsv> {};

TEST_P(BadDriveCsv, ThrowsWithLineAndColumn) {
  const BadCsv& c = GetParam();
  try {
    (void)ReadDriveCsvFromString(c.text, "d.csv");
    FAIL() << "no error for:\n" << c.text;
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find(c.fragment), std::string::npos)
        << "message:  " << e.what() << "\nexpected: " << c.fragment;
    if (c.hint != nullptr) {
      EXPECT_NE(e.hint().find(c.hint), std::string::npos) << e.hint();
    }
  }
}

INSTANTIATE_TEST_SUITE_P(DriveCsv, BadDriveCsv, ::testing::ValuesIn(kBadCsv),
                         [](const auto& test_info) { return std::string(test_info.param.name); });

struct BadCsvFile {
  const char* file;
  const char* fragment;  // after "<path>:"
};

const BadCsvFile kBadCsvFiles[] = {
    {"drive_missing_value_column.csv", "1:3: error: expected a header with exactly the columns"},
    {"drive_non_numeric.csv", "3:3: error: expected a finite number in column value, found 'abc'"},
    {"drive_time_not_increasing.csv", "4:1: error: expected t strictly increasing"},
    {"drive_one_row.csv", "2:1: error: expected at least 2 rows"},
    {"drive_nan.csv", "2:3: error: expected a finite number in column value, found 'nan'"},
};

class BadDriveCsvFile : public ::testing::TestWithParam<BadCsvFile> {};

TEST_P(BadDriveCsvFile, NamesTheFile) {
  const std::filesystem::path path = kDataDir / "bad" / GetParam().file;
  ASSERT_TRUE(std::filesystem::exists(path)) << path;
  try {
    (void)ReadDriveCsv(path);
    FAIL() << "no error for " << path;
  } catch (const InputError& e) {
    const std::string expected = path.string() + ":" + GetParam().fragment;
    EXPECT_NE(std::string(e.what()).find(expected), std::string::npos)
        << "message:  " << e.what() << "\nexpected: " << expected;
  }
}

INSTANTIATE_TEST_SUITE_P(DriveCsv, BadDriveCsvFile, ::testing::ValuesIn(kBadCsvFiles),
                         [](const auto& test_info) {
                           std::string n = test_info.param.file;
                           n = n.substr(0, n.find('.'));
                           for (char& ch : n) ch = ch == '_' ? 'X' : ch;
                           return n;
                         });

TEST(DriveCsv, MissingFile) {
  EXPECT_THROW((void)ReadDriveCsv(kDataDir / "bad" / "no_such_drive.csv"), InputError);
}

TEST(DriveCsv, CheckCoversAcceptsACoveringDrive) {
  const DriveCsv d = ReadDriveCsvFromString("t,value\n0,1\n9,2\n", "d.csv");
  EXPECT_NO_THROW(CheckCovers(d, 0.0, 9.0));
  EXPECT_NO_THROW(CheckCovers(d, 1.0, 8.0));
  // Printed with 12 digits: within the 1e-9 relative tolerance.
  const DriveCsv printed = ReadDriveCsvFromString("t,value\n0,1\n8.99999999999,2\n", "p.csv");
  EXPECT_NO_THROW(CheckCovers(printed, 0.0, 9.0));
}

TEST(DriveCsv, CheckCoversNamesTheRowThatFallsShort) {
  const DriveCsv d = ReadDriveCsvFromString("t,value\n0.5,1\n\n8,2\n", "d.csv");
  try {
    CheckCovers(d, 0.0, 9.0);
    FAIL();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("d.csv:2:1: error: expected a first time t <= 0 s (the "
                                         "drive must cover the run [0, 9] s), found t = 0.5 s"),
              std::string::npos)
        << e.what();
  }
  const DriveCsv late = ReadDriveCsvFromString("t,value\n0,1\n\n8,2\n", "d.csv");
  try {
    CheckCovers(late, 0.0, 9.0, "given.csv");
    FAIL();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("given.csv:4:1: error: expected a last time t >= 9 s"),
              std::string::npos)
        << e.what();
  }
}

// ---------------------------------------------------------------------------------------------
// Drives named by their channels, and the crane kind and drive variant they were made for.

using ::testing::HasSubstr;

std::string What(const std::function<void()>& f) {
  try {
    f();
  } catch (const InputError& e) {
    return e.what();
  }
  return "no error";
}

TEST(DriveCsv, ReadsTheColumnOfTheModelsChannel) {
  const DriveCsv d = ReadDriveCsvFromString("t,torque\n0,0.5\n9,0.7\n", "d.csv", {"torque"});
  ASSERT_EQ(d.columns.size(), 1u);
  EXPECT_EQ(d.columns[0].name, "torque");
  EXPECT_EQ(d.columns[0].value, (std::vector<double>{0.5, 0.7}));
  // With a single channel its column may still be called `value` (files of earlier versions).
  const DriveCsv v = ReadDriveCsvFromString("value,t\n0.5,0\n0.7,9\n", "v.csv", {"torque"});
  EXPECT_EQ(v.columns[0].name, "torque");
  EXPECT_EQ(v.columns[0].value, d.columns[0].value);
  EXPECT_EQ(v.t, d.t);
}

TEST(DriveCsv, AColumnOfAnotherChannelNamesTheExpectedOnes) {
  EXPECT_THAT(What([] { (void)ReadDriveCsvFromString("t,acceleration\n0,1\n9,2\n", "d.csv", {"torque"}); }),
              HasSubstr("d.csv:1:3: error: expected a header with exactly the columns 't' (s) and "
                      "'torque', found column 'acceleration'"));
  EXPECT_THAT(What([] { (void)ReadDriveCsvFromString("t,torque\n0,1\n9,2\n", "d.csv", {"a", "b"}); }),
              HasSubstr("d.csv:1:3: error: expected a header with exactly the columns 't' (s), 'a' "
                      "and 'b', found column 'torque'"));
  EXPECT_THAT(What([] { (void)ReadDriveCsvFromString("t,b\n0,1\n9,2\n", "d.csv", {"a", "b"}); }),
              HasSubstr("d.csv:1:1: error: expected a header with exactly the columns 't' (s), 'a' "
                      "and 'b', found no column 'a'"));
}

TEST(DriveCsv, SeveralChannelsInAnyOrderMayLeaveCellsEmpty) {
  const DriveCsv d =
      ReadDriveCsvFromString("t,b,a\n0,1,\n1,,2\n2,3,4\n", "d.csv", {"a", "b"});
  ASSERT_EQ(d.columns.size(), 2u);  // in the order of the channels asked for
  EXPECT_EQ(d.columns[0].name, "a");
  EXPECT_EQ(d.columns[0].header_column, 5);
  EXPECT_EQ(d.columns[1].name, "b");
  EXPECT_EQ(d.columns[1].header_column, 3);
  std::vector<double> t, v;
  std::vector<int> lines;
  d.Nodes(0, &t, &v, &lines);
  EXPECT_EQ(t, (std::vector<double>{1.0, 2.0}));
  EXPECT_EQ(v, (std::vector<double>{2.0, 4.0}));
  EXPECT_EQ(lines, (std::vector<int>{3, 4}));
  d.Nodes(1, &t, &v, &lines);
  EXPECT_EQ(t, (std::vector<double>{0.0, 2.0}));
  EXPECT_EQ(v, (std::vector<double>{1.0, 3.0}));
  EXPECT_EQ(lines, (std::vector<int>{2, 4}));
  // Each channel needs two nodes, and covers the run on its own.
  EXPECT_THAT(What([] { (void)ReadDriveCsvFromString("t,a,b\n0,1,\n1,2,3\n", "d.csv", {"a", "b"}); }),
              HasSubstr("d.csv:3:5: error: expected at least 2 nodes of column b, found 1 node"));
  EXPECT_THAT(What([&] { CheckCovers(d, 0.0, 2.0); }),
              HasSubstr("d.csv:3:1: error: expected a first time t <= 0 s of column a (the drive "
                      "must cover the run [0, 2] s), found t = 1 s"));
  // With one channel an empty cell is an error (no node would be a gap in the only drive).
  EXPECT_THAT(What([] { (void)ReadDriveCsvFromString("t,a\n0,1\n1,\n", "d.csv", {"a"}); }),
              HasSubstr("d.csv:3:3: error: expected a finite number in column a, found an empty cell"));
}

// A drive outside its channel's bounds (a torque 100 times too large: another unit) is warned
// about at the row of its farthest value, per channel; a drive within them is not.
TEST(DriveCsv, DriveBoundWarningsNameTheRowTheValueAndTheBounds) {
  optim::UniformLayout layout;
  layout.t_end = 2.0;
  layout.intervals = 2;
  optim::DriveParameterisation p;
  p.AddChannel({"a", "m_N g r_b", std::make_shared<optim::UniformLayout>(layout), 0.0, 1.8});
  p.AddChannel({"b", "rad/s^2", std::make_shared<optim::UniformLayout>(layout), -4.0, 4.0});
  const DriveCsv d = ReadDriveCsvFromString("t,a,b\n0,0.5,-1\n1,180,-5\n2,90,1\n", "d.csv", {"a", "b"});
  const auto w = DriveBoundWarnings(d, p);
  ASSERT_EQ(w.size(), 2u);
  EXPECT_EQ(w[0], "d.csv:3: warning: drive 'a' reaches 180 m_N g r_b at t = 1 s, outside its "
                  "bounds [0, 1.8] m_N g r_b in the model (is the drive in another unit?)");
  EXPECT_THAT(w[1], HasSubstr("d.csv:3: warning: drive 'b' reaches -5 rad/s^2 at t = 1 s"));
  const DriveCsv ok = ReadDriveCsvFromString("t,a,b\n0,0,-4\n1,1.8,4\n2,1,0\n", "d.csv", {"a", "b"});
  EXPECT_TRUE(DriveBoundWarnings(ok, p).empty());
}

TEST(DriveCsv, KindAndVariantLinesBeforeTheHeaderAreRead) {
  const DriveCsv d = ReadDriveCsvFromString(
      "# rfekit drive file\n# kind: onshore\n#variant:  acceleration \nt,acceleration\n0,1\n"
      "# kind: other (after the header: a plain comment)\n9,1\n",
      "d.csv", {"acceleration"});
  EXPECT_EQ(d.kind, "onshore");
  EXPECT_EQ(d.kind_line, 2);
  EXPECT_EQ(d.variant, "acceleration");
  EXPECT_EQ(d.variant_line, 3);
  EXPECT_EQ(d.header_line, 4);
  EXPECT_EQ(d.line, (std::vector<int>{5, 7}));
}

TEST(DriveCsv, ADriveOfAnotherKindOrVariantIsRefusedAtItsLine) {
  const DriveCsv d =
      ReadDriveCsvFromString("# kind: onshore\n# variant: torque\nt,value\n0,1\n9,1\n", "d.csv");
  EXPECT_NO_THROW(CheckDriveMatches(d, "onshore", "torque"));
  try {
    CheckDriveMatches(d, "onshore", "acceleration");
    FAIL() << "a torque drive accepted for the acceleration variant";
  } catch (const InputError& e) {
    EXPECT_EQ(e.line(), 2);
    EXPECT_EQ(e.key(), "variant");
    EXPECT_NE(std::string(e.what()).find(
                  "d.csv:2:1: error: key 'variant': expected a drive of the acceleration variant "
                  "(the one asked for), found a drive of the torque variant"),
              std::string::npos)
        << e.what();
    EXPECT_NE(e.hint().find("--variant torque"), std::string::npos) << e.hint();
  }
  EXPECT_THAT(What([&] { CheckDriveMatches(d, "offshore", "torque"); }),
              HasSubstr("d.csv:1:1: error: key 'kind': expected a drive of the offshore crane, found "
                      "a drive of the onshore crane"));
  // Read for a kind and variant, the file is refused at its line before its columns are read:
  // a `t,torque` drive asked for as an acceleration drive names the variant, not the column.
  const std::string torque_drive = "# kind: onshore\n# variant: torque\nt,torque\n0,1\n9,1\n";
  EXPECT_THAT(What([&] {
                (void)ReadDriveCsvFromString(torque_drive, "d.csv", {"acceleration"}, "onshore",
                                             "acceleration");
              }),
              HasSubstr("d.csv:2:1: error: key 'variant': expected a drive of the acceleration "
                        "variant (the one asked for), found a drive of the torque variant"));
  EXPECT_NO_THROW((void)ReadDriveCsvFromString(torque_drive, "d.csv", {"torque"}, "onshore", "torque"));
  // An empty kind or variant is not checked.
  EXPECT_NO_THROW(CheckDriveMatches(d, "", ""));
  // A drive that records neither (hand-written, or of an earlier version) is not refused.
  const DriveCsv plain = ReadDriveCsvFromString("t,value\n0,1\n9,1\n", "p.csv");
  EXPECT_NO_THROW(CheckDriveMatches(plain, "offshore", "acceleration"));
}

TEST(DriveCsv, ControlCharactersQuotedFromTheFileAreEscaped) {
  // An ESC in a column name would otherwise reach the terminal through the message.
  const std::string message = What([&] {
    (void)ReadDriveCsvFromString("t,tor\x1bque\n0,1\n9,1\n", "d.csv", {"torque"}, "onshore", "torque");
  });
  EXPECT_THAT(message, HasSubstr("found column 'tor\\x1bque'"));
  for (const char c : message) EXPECT_TRUE(c == '\n' || static_cast<unsigned char>(c) >= 0x20) << message;
}

TEST(DriveCsv, DriveCsvTextReadsBackExactly) {
  const std::vector<DriveCsvChannel> one = {
      {"torque", "m_N g r_b", {0.0, 1.125, 9.0}, {0.05, 1.0 / 3.0, 0.7}}};
  const std::string text = DriveCsvText("onshore", "torque", one);
  EXPECT_NE(text.find("\nt,torque\n"), std::string::npos) << text;
  const DriveCsv d = ReadDriveCsvFromString(text, "t.csv", {"torque"});
  EXPECT_EQ(d.kind, "onshore");
  EXPECT_EQ(d.variant, "torque");
  EXPECT_EQ(d.t, one[0].t);
  EXPECT_EQ(d.columns[0].value, one[0].value);  // shortest round-trip numbers
  // Channels on different nodes: one row per node time of any channel, empty cells elsewhere.
  const std::vector<DriveCsvChannel> two = {{"a", "-", {0.0, 2.0}, {1.0, 2.0}},
                                            {"b", "-", {0.0, 1.0, 2.0}, {3.0, 4.0, 5.0}}};
  const DriveCsv r = ReadDriveCsvFromString(DriveCsvText("k", "v", two), "t.csv", {"a", "b"});
  EXPECT_EQ(r.t, (std::vector<double>{0.0, 1.0, 2.0}));
  for (int k = 0; k < 2; ++k) {
    std::vector<double> t, v;
    r.Nodes(k, &t, &v);
    EXPECT_EQ(t, two[static_cast<size_t>(k)].t) << k;
    EXPECT_EQ(v, two[static_cast<size_t>(k)].value) << k;
  }
}

}  // namespace
}  // namespace rfekit::io
