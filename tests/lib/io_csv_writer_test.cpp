// CsvWriter: the header and rows are plain RFC 4180 CSV, and every value reads
// back as exactly the double that was written.

#include <gtest/gtest.h>

#include <unistd.h>

#include <charconv>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <limits>
#include <numbers>
#include <sstream>
#include <string>
#include <vector>

#include "lib/io/csv_writer.h"
#include "lib/io/number_text.h"

namespace shotdyn {
namespace {

std::vector<std::string> Split(const std::string& line) {
  std::vector<std::string> fields;
  std::stringstream stream(line);
  std::string field;
  while (std::getline(stream, field, ',')) fields.push_back(field);
  return fields;
}

double Parse(const std::string& text) {
  double value = 0.0;
  const auto result = std::from_chars(text.data(), text.data() + text.size(), value);
  EXPECT_EQ(result.ptr, text.data() + text.size()) << "not a complete number: " << text;
  return value;
}

// Values chosen to break anything short of round-trip precision: non-terminating
// binary fractions, the extremes of the range, subnormals, signed zero.
const std::vector<double> kAwkward = {
    0.1, 1.0 / 3.0, std::numbers::pi, -2e11, 6.02214076e23, 1e-300,
    std::numeric_limits<double>::max(), std::numeric_limits<double>::lowest(),
    std::numeric_limits<double>::min(), std::numeric_limits<double>::denorm_min(),
    std::nextafter(1.0, 2.0), 123456789012345678.0, -0.0, 0.0, 42.0};

TEST(CsvWriter, ValuesRoundTripExactly) {
  std::ostringstream out;
  CsvWriter csv(out, {"t", "value"});
  for (std::size_t i = 0; i < kAwkward.size(); ++i) csv.WriteRow({static_cast<double>(i), kAwkward[i]});
  csv.Close();
  EXPECT_EQ(csv.rows_written(), kAwkward.size());

  std::istringstream in(out.str());
  std::string line;
  std::getline(in, line);
  EXPECT_EQ(line, "t,value");
  for (double expected : kAwkward) {
    ASSERT_TRUE(std::getline(in, line));
    const auto fields = Split(line);
    ASSERT_EQ(fields.size(), 2U) << line;
    const double value = Parse(fields[1]);
    EXPECT_EQ(value, expected) << fields[1];
    EXPECT_EQ(std::signbit(value), std::signbit(expected)) << fields[1];
  }
  EXPECT_FALSE(std::getline(in, line));
}

TEST(CsvWriter, UsesTheShortestExactForm) {
  std::ostringstream out;
  CsvWriter csv(out, {"a", "b", "c", "d"});
  csv.WriteRow({0.1, -2e11, 1.5, 100.0});
  EXPECT_EQ(out.str(), "a,b,c,d\n0.1,-2e+11,1.5,100\n");
}

TEST(CsvWriter, NonFiniteValuesAreWordsPandasReads) {
  EXPECT_EQ(FormatDouble(std::numeric_limits<double>::quiet_NaN()), "nan");
  EXPECT_EQ(FormatDouble(-std::numeric_limits<double>::quiet_NaN()), "nan");
  EXPECT_EQ(FormatDouble(std::numeric_limits<double>::infinity()), "inf");
  EXPECT_EQ(FormatDouble(-std::numeric_limits<double>::infinity()), "-inf");
}

TEST(CsvWriter, QuotesOnlyColumnNamesThatNeedIt) {
  std::ostringstream out;
  CsvWriter csv(out, {"t_s", "p_GN_G[0]", "force, N", "say \"hi\""});
  EXPECT_EQ(out.str(), "t_s,p_GN_G[0],\"force, N\",\"say \"\"hi\"\"\"\n");
}

TEST(CsvWriter, RejectsRowsOfTheWrongWidthAndBadHeaders) {
  std::ostringstream out;
  CsvWriter csv(out, {"a", "b"});
  EXPECT_THROW(csv.WriteRow({1.0}), std::invalid_argument);
  EXPECT_THROW(csv.WriteRow({1.0, 2.0, 3.0}), std::invalid_argument);
  EXPECT_EQ(csv.rows_written(), 0U);
  EXPECT_THROW(CsvWriter(out, {}), std::invalid_argument);
  EXPECT_THROW(CsvWriter(out, {"a", "a"}), std::invalid_argument);
}

TEST(CsvWriter, WritesAFileThatReadsBack) {
  const std::filesystem::path path =
      std::filesystem::temp_directory_path() / ("shotdyn_csv_" + std::to_string(::getpid()) + ".csv");
  {
    CsvWriter csv(path, {"t", "x"});
    csv.WriteRow({0.0, 0.1});
    csv.WriteRow(std::vector<double>{1e-3, 1.0 / 3.0});
    csv.Close();
  }
  std::ifstream in(path, std::ios::binary);
  const std::string text{std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
  std::filesystem::remove(path);
  EXPECT_EQ(text, "t,x\n0,0.1\n0.001," + FormatDouble(1.0 / 3.0) + "\n");
  EXPECT_EQ(Parse(FormatDouble(1.0 / 3.0)), 1.0 / 3.0);
}

TEST(CsvWriter, FailsWhenTheFileCannotBeCreated) {
  EXPECT_THROW(CsvWriter("/nonexistent/dir/x.csv", {"a"}), std::runtime_error);
}

}  // namespace
}  // namespace shotdyn
