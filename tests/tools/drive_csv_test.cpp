// Drive CSV files: good files in all allowed shapes, and every bad one with file:line:column.

#include "tools/drive_csv.h"

#include <filesystem>
#include <string>

#include <gtest/gtest.h>

#include "tools/input_error.h"

namespace rfekit::tools {
namespace {

const std::filesystem::path kDataDir = RFEKIT_TEST_DATA_DIR;

TEST(DriveCsv, ReadsAGoodFileWithCommentsAndBlankLines) {
  const DriveCsv d = ReadDriveCsv(kDataDir / "drive_good.csv");
  EXPECT_EQ(d.t, (std::vector<double>{0.0, 1.125, 2.25, 9.0}));
  EXPECT_EQ(d.value, (std::vector<double>{0.05, 0.05, 1.0, 0.7}));
  EXPECT_EQ(d.line, (std::vector<int>{3, 5, 6, 7}));
  EXPECT_EQ(d.source, (kDataDir / "drive_good.csv").string());
}

TEST(DriveCsv, ColumnsInEitherOrderWithSpacesCrlfAndExponents) {
  const DriveCsv d =
      ReadDriveCsvFromString("value , t\r\n  1.5e-1 ,0\r\n# mid comment\r\n-2, 3.5 \r\n");
  EXPECT_EQ(d.t, (std::vector<double>{0.0, 3.5}));
  EXPECT_EQ(d.value, (std::vector<double>{0.15, -2.0}));
}

TEST(DriveCsv, NoTrailingNewlineIsFine) {
  const DriveCsv d = ReadDriveCsvFromString("t,value\n0,1\n1,2");
  EXPECT_EQ(d.t.size(), 2u);
  EXPECT_EQ(d.value[1], 2.0);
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
                                         "drive must cover the lift [0, 9] s), found t = 0.5 s"),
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

}  // namespace
}  // namespace rfekit::tools
