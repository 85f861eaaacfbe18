// CSV tables: a well-formed table reads into named columns with the values and
// line numbers written in it; every kind of bad table throws InputError naming
// the file, the line, the column and what was expected.

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <string>

#include <unistd.h>

#include "lib/io/csv_table.h"
#include "lib/io/input_error.h"

namespace shotdyn {
namespace {

namespace fs = std::filesystem;

const CsvTableRules kDefaultRules;

CsvTable Parse(const std::string& text, const CsvTableRules& rules = kDefaultRules) {
  return ParseCsvTable(text, "table.csv", rules);
}

/// The InputError that parsing `text` throws (fails the test if none is thrown).
InputError ErrorOf(const std::string& text, const CsvTableRules& rules = kDefaultRules) {
  try {
    (void)Parse(text, rules);
  } catch (const InputError& e) {
    return e;
  }
  ADD_FAILURE() << "no InputError for:\n" << text;
  return InputError("", "", 0, "");
}

testing::AssertionResult MessageHas(const InputError& e, const std::string& part) {
  const std::string what = e.what();
  if (what.find(part) != std::string::npos) return testing::AssertionSuccess();
  return testing::AssertionFailure() << "'" << part << "' not in: " << what;
}

TEST(CsvTable, ReadsNamedColumnsWithCommentsBlanksSpacesAndCrlf) {
  const CsvTable t = Parse(
      "\xEF\xBB\xBF# base pressure\r\n"
      "\r\n"
      " t_s , \"p_pa\"\r\n"
      "0, 1e5\r\n"
      "# mid-table comment\r\n"
      "\t1.5e-4 ,\t+3.25e8\r\n"
      "\r\n"
      "2e-4,-7");  // no final line end
  EXPECT_EQ(t.source, "table.csv");
  ASSERT_EQ(t.header, (std::vector<std::string>{"t_s", "p_pa"}));
  EXPECT_EQ(t.header_line, 3);
  EXPECT_EQ(t.RowCount(), 3u);
  EXPECT_EQ(t.row_lines, (std::vector<int>{4, 6, 8}));
  // Exact comparisons: from_chars rounds correctly, so these are the doubles the text names.
  EXPECT_EQ(t.Column("t_s"), (std::vector<double>{0.0, 1.5e-4, 2e-4}));
  EXPECT_EQ(t.Column("p_pa"), (std::vector<double>{1e5, 3.25e8, -7.0}));
  EXPECT_EQ(t.ColumnIndex("p_pa"), 1u);
  EXPECT_FALSE(t.ColumnIndex("x").has_value());
}

TEST(CsvTable, SingleColumnAndNonMonotonicFirstColumnWhenAllowed) {
  CsvTableRules rules;
  rules.first_column_strictly_increasing = false;
  rules.min_rows = 1;
  const CsvTable t = Parse("r\n3\n1\n1\n", rules);
  EXPECT_EQ(t.Column("r"), (std::vector<double>{3, 1, 1}));
}

TEST(CsvTable, MissingColumnLookupNamesTheColumnsThereAre) {
  const CsvTable t = Parse("t,x\n0,1\n1,2\n");
  try {
    (void)t.Column("p");
    FAIL() << "no error for a missing column";
  } catch (const InputError& e) {
    EXPECT_EQ(e.line(), 1);
    EXPECT_TRUE(MessageHas(e, "table.csv:1: no column 'p'; the header has 't', 'x'"));
  }
}

TEST(CsvTable, EmptyFile) {
  for (const char* text : {"", "\n\n", " \r\n\t\n"}) {
    const InputError e = ErrorOf(text);
    EXPECT_TRUE(MessageHas(e, "table.csv: the file is empty: expected a header row of column names"));
  }
}

TEST(CsvTable, OnlyComments) {
  EXPECT_TRUE(MessageHas(ErrorOf("# nothing\n# here\n"), "the file has only comments"));
}

TEST(CsvTable, HeaderMissing) {
  const InputError e = ErrorOf("# t, p\n0, 1\n1, 2\n");
  EXPECT_EQ(e.line(), 2);
  EXPECT_TRUE(MessageHas(e, "table.csv:2: expected a header row of column names before the numbers, got '0, 1'"));
}

TEST(CsvTable, HeaderNameEmptyOrRepeated) {
  EXPECT_TRUE(MessageHas(ErrorOf("t,,p\n"), "table.csv:1: header column 2 has no name"));
  EXPECT_TRUE(MessageHas(ErrorOf("t,p,\n"), "header column 3 has no name"));
  EXPECT_TRUE(MessageHas(ErrorOf("t,p,t\n"), "column 't' appears twice in the header"));
}

TEST(CsvTable, NonNumericCell) {
  const InputError e = ErrorOf("t,p\n0,1\n1,abc\n");
  EXPECT_EQ(e.file(), "table.csv");
  EXPECT_EQ(e.line(), 3);
  EXPECT_TRUE(MessageHas(e, "table.csv:3: column 'p': expected a number, got 'abc'"));
  // A decimal comma is not a number in this format; neither is hex or a trailing unit.
  EXPECT_TRUE(MessageHas(ErrorOf("t;p\n0;1\n1;2\n"), "column 't;p': expected a number, got '0;1'"));
  EXPECT_TRUE(MessageHas(ErrorOf("t,p\n0,0x10\n"), "got '0x10'"));
  EXPECT_TRUE(MessageHas(ErrorOf("t,p\n0,5 MPa\n"), "got '5 MPa'"));
  EXPECT_TRUE(MessageHas(ErrorOf("t,p\n0,+\n"), "got '+'"));
  EXPECT_TRUE(MessageHas(ErrorOf("t,p\n0,+-1\n"), "got '+-1'"));
}

TEST(CsvTable, EmptyCell) {
  EXPECT_TRUE(MessageHas(ErrorOf("t,p\n0,1\n1, \n"), "table.csv:3: column 'p': expected a number, got an empty cell"));
}

TEST(CsvTable, NanAndInfinity) {
  for (const char* cell : {"nan", "NaN", "inf", "-inf", "Infinity"}) {
    const InputError e = ErrorOf(std::string("t,p\n0,1\n1,") + cell + "\n");
    EXPECT_EQ(e.line(), 3) << cell;
    EXPECT_TRUE(MessageHas(e, "column 'p': expected a finite number, got '" + std::string(cell) +
                                  "' (NaN and infinity are not allowed)"));
  }
}

TEST(CsvTable, OutOfRangeOfADouble) {
  EXPECT_TRUE(MessageHas(ErrorOf("t,p\n0,1e999\n"), "column 'p': expected a finite number, got '1e999' (outside"));
}

TEST(CsvTable, RaggedRow) {
  const InputError e = ErrorOf("t,p\n0,1\n1,2,3\n");
  EXPECT_EQ(e.line(), 3);
  EXPECT_TRUE(MessageHas(e, "table.csv:3: row has 3 cells, expected 2 (one per header column: 't', 'p')"));
  EXPECT_TRUE(MessageHas(ErrorOf("t,p\n0\n"), "table.csv:2: row has 1 cell, expected 2"));
}

TEST(CsvTable, MissingRequiredColumn) {
  CsvTableRules rules;
  rules.required_columns = {"t_s", "p_pa"};
  const InputError e = ErrorOf("# header follows\nt_s,P_pa\n0,1\n1,2\n", rules);
  EXPECT_EQ(e.line(), 2);
  EXPECT_TRUE(MessageHas(e, "table.csv:2: no column 'p_pa' (required); the header has 't_s', 'P_pa'"));
}

TEST(CsvTable, FirstColumnNotStrictlyIncreasing) {
  const InputError repeated = ErrorOf("t,p\n0,1\n0.5,2\n0.5,3\n");
  EXPECT_EQ(repeated.line(), 4);
  EXPECT_TRUE(MessageHas(repeated,
                         "table.csv:4: column 't': expected strictly increasing values, got 0.5 after 0.5 (line 3)"));
  EXPECT_TRUE(MessageHas(ErrorOf("t,p\n1,1\n# c\n0,2\n"), "table.csv:4: column 't': expected strictly increasing "
                                                         "values, got 0 after 1 (line 2)"));
}

TEST(CsvTable, TooFewRows) {
  EXPECT_TRUE(MessageHas(ErrorOf("t,p\n"), "table.csv: has 0 data rows, expected at least 2"));
  EXPECT_TRUE(MessageHas(ErrorOf("t,p\n0,1\n"), "table.csv: has 1 data row, expected at least 2"));
}

TEST(CsvTable, TooManyRows) {
  CsvTableRules rules;
  rules.max_rows = 3;
  EXPECT_NO_THROW((void)Parse("t\n1\n2\n3\n", rules));
  const InputError e = ErrorOf("t\n1\n2\n3\n4\n", rules);
  EXPECT_EQ(e.line(), 5);
  EXPECT_TRUE(MessageHas(e, "more than 3 data rows: expected at most 3"));
}

TEST(CsvTable, BinaryGarbageGivesAShortPrintableMessage) {
  std::string text = "t,p\n0,";
  text += std::string("\x01\xff\0", 3) + std::string(200, 'z') + "\n";
  const InputError e = ErrorOf(text);
  const std::string what = e.what();
  EXPECT_TRUE(MessageHas(e, "got '\\x01\\xff\\x00zzz"));
  EXPECT_LT(what.size(), 160u) << what;
  EXPECT_EQ(what.find('\n'), std::string::npos);
}

class CsvFile : public testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() / ("shotdyn-csv-test-" + std::to_string(::getpid()));
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }
  fs::path dir_;
};

TEST_F(CsvFile, ReadsAFileAndNamesItInErrors) {
  const fs::path good = dir_ / "pressure.csv";
  std::ofstream(good) << "t_s,p_pa\n0,0\n1e-3,5e8\n";
  const CsvTable t = ReadCsvTable(good.string(), kDefaultRules);
  EXPECT_EQ(t.source, good.string());
  EXPECT_EQ(t.Column("p_pa").back(), 5e8);

  const fs::path bad = dir_ / "bad.csv";
  std::ofstream(bad) << "t_s,p_pa\n0,0\n1e-3,nan\n";
  try {
    (void)ReadCsvTable(bad.string(), kDefaultRules);
    FAIL() << "no error for a NaN cell";
  } catch (const InputError& e) {
    EXPECT_TRUE(MessageHas(e, bad.string() + ":3: column 'p_pa': expected a finite number"));
  }
}

TEST_F(CsvFile, MissingFile) {
  const std::string path = (dir_ / "absent.csv").string();
  try {
    (void)ReadCsvTable(path, kDefaultRules);
    FAIL() << "no error for a missing file";
  } catch (const InputError& e) {
    EXPECT_TRUE(MessageHas(e, path + ": cannot open the CSV file: No such file or directory"));
  }
}

TEST_F(CsvFile, DirectoryIsNotAFile) {
  try {
    (void)ReadCsvTable(dir_.string(), kDefaultRules);
    FAIL() << "no error for a directory";
  } catch (const InputError& e) {
    EXPECT_TRUE(MessageHas(e, "cannot read the CSV file: it is a directory"));
  }
}

TEST_F(CsvFile, UnreadableFile) {
  if (::geteuid() == 0) GTEST_SKIP() << "root reads files whatever their permissions";
  const fs::path locked = dir_ / "locked.csv";
  std::ofstream(locked) << "t,p\n0,1\n1,2\n";
  fs::permissions(locked, fs::perms::none);
  try {
    (void)ReadCsvTable(locked.string(), kDefaultRules);
    FAIL() << "no error for an unreadable file";
  } catch (const InputError& e) {
    EXPECT_TRUE(MessageHas(e, "cannot open the CSV file: Permission denied"));
  }
}

}  // namespace
}  // namespace shotdyn
