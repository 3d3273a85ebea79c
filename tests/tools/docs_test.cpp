// The docs stand alone (issue 15): every relative link and image in README.md, docs/ and
// examples/ resolves to a file of the repository, and nothing cites files outside it (the
// design notes the project started from are not part of it).
#include <filesystem>
#include <regex>
#include <set>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "tests/support/files.h"

namespace rfekit {
namespace {

namespace fs = std::filesystem;
using rfekit::testing::ReadAll;

std::vector<fs::path> MarkdownFiles() {
  const fs::path root = RFEKIT_SOURCE_DIR;
  std::vector<fs::path> files = {root / "README.md"};
  for (const char* dir : {"docs", "examples"}) {
    for (const auto& e : fs::recursive_directory_iterator(root / dir)) {
      if (e.path().extension() == ".md") files.push_back(e.path());
    }
  }
  return files;
}

// The text without fenced code blocks and inline code (where "f(t)" is code, not a link).
std::string WithoutCode(const std::string& text) {
  std::string out;
  bool fenced = false;
  std::size_t start = 0;
  while (start < text.size()) {
    std::size_t end = text.find('\n', start);
    if (end == std::string::npos) end = text.size();
    const std::string line = text.substr(start, end - start);
    start = end + 1;
    if (line.find("```") != std::string::npos) {
      fenced = !fenced;
      continue;
    }
    if (fenced) continue;
    bool in_code = false;
    for (const char c : line) {
      if (c == '`') in_code = !in_code;
      else if (!in_code) out += c;
    }
    out += '\n';
  }
  return out;
}

TEST(Docs, EveryRelativeLinkAndImageExists) {
  // [text](target) and ![alt](target); the target up to a space, ')' or '#'.
  const std::regex link(R"(\]\(([^)\s#]+)(#[^)\s]*)?\))");
  int checked = 0;
  for (const auto& file : MarkdownFiles()) {
    const std::string text = WithoutCode(ReadAll(file));
    for (auto it = std::sregex_iterator(text.begin(), text.end(), link); it != std::sregex_iterator();
         ++it) {
      const std::string target = (*it)[1];
      if (target.find("://") != std::string::npos || target.rfind("mailto:", 0) == 0) continue;
      ++checked;
      EXPECT_TRUE(fs::exists(file.parent_path() / target))
          << file.lexically_relative(RFEKIT_SOURCE_DIR) << " links to " << target
          << ", which does not exist";
    }
  }
  EXPECT_GT(checked, 10);
}

// Every markdown file a doc or a source names ("docs/map.md", "see optimisation.md") is one of the
// repository's, and no relative path ("../x/y") leads out of the repository.
TEST(Docs, NothingCitesFilesOutsideTheRepository) {
  const fs::path root = fs::path(RFEKIT_SOURCE_DIR).lexically_normal();
  std::vector<fs::path> files = MarkdownFiles();
  std::set<std::string> markdown;
  for (const auto& f : files) markdown.insert(f.filename().string());
  for (const char* dir : {"tools", "crane", "rfe", "modal", "optim", "tests", "benchmarks"}) {
    for (const auto& e : fs::recursive_directory_iterator(root / dir)) {
      const auto ext = e.path().extension();
      if (ext == ".h" || ext == ".cpp" || ext == ".py" || ext == ".sh") files.push_back(e.path());
    }
  }
  // A name starts after a non-name character (not after "<kind>-": a template, not a file).
  const std::regex named(R"((?:^|[^A-Za-z0-9_./<>-])([A-Za-z0-9][A-Za-z0-9_./-]*)\.md\b)");
  const std::regex upward(R"((?:^|[\s(`'"])((?:\.\./)+[A-Za-z0-9_./-]+))");
  int names = 0;
  for (const auto& file : files) {
    const std::string text = ReadAll(file);
    const auto where = file.lexically_relative(root);
    for (auto it = std::sregex_iterator(text.begin(), text.end(), named); it != std::sregex_iterator();
         ++it) {
      ++names;
      const std::string name = fs::path((*it)[1].str() + ".md").filename().string();
      EXPECT_TRUE(markdown.count(name)) << where << " names " << (*it)[1] << ".md, not in the repository";
    }
    for (auto it = std::sregex_iterator(text.begin(), text.end(), upward); it != std::sregex_iterator();
         ++it) {
      const fs::path target = (file.parent_path() / (*it)[1].str()).lexically_normal();
      const std::string rel = target.lexically_relative(root).string();
      EXPECT_TRUE(!rel.empty() && rel.rfind("..", 0) != 0)
          << where << " points at " << (*it)[1] << ", outside the repository";
    }
  }
  EXPECT_GT(names, 10);
}

}  // namespace
}  // namespace rfekit
