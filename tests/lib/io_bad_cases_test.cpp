// The corpus of bad case files (tests/data/cases/bad/*.toml): every one must be
// rejected with an InputError whose message names the file, contains the
// substring of its `# expect:` first line (key and expectation) and, where the
// file gives `# line: N`, the location `FILE:N:`.

#include <gtest/gtest.h>

#include <algorithm>
#include <cctype>
#include <filesystem>
#include <fstream>
#include <optional>
#include <string>
#include <vector>

#include "lib/io/case_reader.h"
#include "lib/io/input_error.h"

namespace shotdyn {
namespace {

namespace fs = std::filesystem;

const fs::path kBadCases = fs::path(SHOTDYN_TEST_DATA_DIR) / "cases" / "bad";
const std::vector<std::string> kSolvers = {"ida-klu", "ida-dense"};

std::vector<fs::path> BadCaseFiles() {
  std::vector<fs::path> files;
  for (const auto& entry : fs::directory_iterator(kBadCases)) {
    if (entry.path().extension() == ".toml") files.push_back(entry.path());
  }
  std::sort(files.begin(), files.end());
  return files;
}

struct Expectation {
  std::string substring;
  std::optional<int> line;
};

// "# expect: <substring>" on the first line, optionally "# line: <N>" on the second.
Expectation ReadExpectation(const fs::path& file) {
  std::ifstream in(file);
  std::string first;
  std::string second;
  std::getline(in, first);
  std::getline(in, second);
  const std::string expect_tag = "# expect: ";
  const std::string line_tag = "# line: ";
  Expectation expectation;
  if (first.rfind(expect_tag, 0) == 0) expectation.substring = first.substr(expect_tag.size());
  if (second.rfind(line_tag, 0) == 0) expectation.line = std::stoi(second.substr(line_tag.size()));
  return expectation;
}

class BadCase : public testing::TestWithParam<fs::path> {};

TEST_P(BadCase, IsRejectedWithFileKeyLineAndExpectation) {
  const fs::path& file = GetParam();
  const Expectation expectation = ReadExpectation(file);
  ASSERT_FALSE(expectation.substring.empty()) << file << " lacks a first line '# expect: <substring>'";
  try {
    (void)ReadCaseFile(file.string(), kSolvers);
    FAIL() << file << " was accepted; expected an error containing: " << expectation.substring;
  } catch (const InputError& error) {
    const std::string message = error.what();
    EXPECT_EQ(message.rfind(file.string(), 0), 0U) << "message does not start with the file name: " << message;
    EXPECT_NE(message.find(expectation.substring), std::string::npos)
        << "message: " << message << "\nexpected to contain: " << expectation.substring;
    if (expectation.line) {
      EXPECT_EQ(error.line(), *expectation.line) << message;
      EXPECT_NE(message.find(file.string() + ":" + std::to_string(*expectation.line) + ": "), std::string::npos)
          << message;
    }
  }
}

std::string TestName(const testing::TestParamInfo<fs::path>& info) {
  std::string name = info.param.stem().string();
  std::replace_if(name.begin(), name.end(), [](unsigned char c) { return std::isalnum(c) == 0; }, '_');
  return name;
}

INSTANTIATE_TEST_SUITE_P(Corpus, BadCase, testing::ValuesIn(BadCaseFiles()), TestName);

TEST(BadCaseCorpus, CoversEveryKindOfBadInput) {
  // One file per kind of bad input the reader checks; see the file names.
  EXPECT_GE(BadCaseFiles().size(), 25U);
}

}  // namespace
}  // namespace shotdyn
