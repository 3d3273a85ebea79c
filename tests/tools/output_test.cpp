// Outputs are written atomically and never half-written (docs/reliability.md, issue 7).
#include <signal.h>
#include <unistd.h>

#include <atomic>
#include <filesystem>
#include <memory>
#include <thread>
#include <vector>
#include <fstream>
#include <iterator>
#include <string>

#include <gtest/gtest.h>

#include "tests/support/files.h"
#include "tools/io/output.h"
#include "tools/io/report.h"

namespace rfekit::io {
namespace {

namespace fs = std::filesystem;

fs::path FreshDir(const std::string& name) {
  return rfekit::testing::FreshTempDir("output_test", name, true);
}

using rfekit::testing::ReadAll;

int CountEntries(const fs::path& dir) {
  int n = 0;
  for ([[maybe_unused]] const auto& e : fs::directory_iterator(dir)) ++n;
  return n;
}

TEST(Output, AtomicWriteReplacesTheFileAndLeavesNoTemporary) {
  const fs::path dir = FreshDir("replace");
  WriteFileAtomically(dir / "a.txt", "first");
  WriteFileAtomically(dir / "a.txt", "second");
  EXPECT_EQ(ReadAll(dir / "a.txt"), "second");
  EXPECT_EQ(CountEntries(dir), 1);
  fs::remove_all(dir);
}

TEST(Output, AtomicWriteCreatesMissingFolders) {
  const fs::path dir = FreshDir("mkdir");
  WriteFileAtomically(dir / "x" / "y" / "b.json", "{}\n");
  EXPECT_EQ(ReadAll(dir / "x" / "y" / "b.json"), "{}\n");
  fs::remove_all(dir);
}

TEST(Output, FailedWriteNamesThePathAndKeepsTheOldFile) {
  const fs::path dir = FreshDir("fail");
  WriteFileAtomically(dir / "c.txt", "kept");
  // The destination is a non-empty folder: rename fails, the temporary is removed.
  fs::create_directories(dir / "d.txt" / "inner");
  try {
    WriteFileAtomically(dir / "d.txt", "never");
    FAIL() << "expected an exception";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("d.txt"), std::string::npos) << e.what();
  }
  EXPECT_EQ(ReadAll(dir / "c.txt"), "kept");
  EXPECT_EQ(CountEntries(dir), 2);  // c.txt and the d.txt folder, no temporary
  fs::remove_all(dir);
}

TEST(Output, InterruptDuringWriteRemovesTheTemporaryAndKeepsEarlierResults) {
  const fs::path dir = FreshDir("interrupt");
  WriteFileAtomically(dir / "summary.json", "earlier result\n");
  // A child process installs the handlers, rewrites a large file in a loop and is killed with
  // SIGTERM part-way through a write.
  const pid_t child = ::fork();
  ASSERT_GE(child, 0);
  if (child == 0) {
    InstallInterruptHandlers();
    const std::string big(64 << 20, 'x');
    for (;;) WriteFileAtomically(dir / "summary.json", big);
  }
  ::usleep(300000);
  ::kill(child, SIGTERM);
  int status = 0;
  ::waitpid(child, &status, 0);
  ASSERT_TRUE(WIFEXITED(status));
  EXPECT_EQ(WEXITSTATUS(status), 128 + SIGTERM);
  // Either the earlier result or a complete new one, never a partial file, never a temporary.
  const std::string content = ReadAll(dir / "summary.json");
  EXPECT_TRUE(content == "earlier result\n" || content.size() == (64u << 20)) << content.size();
  EXPECT_EQ(CountEntries(dir), 1);
  fs::remove_all(dir);
}

// Threads writing the same file and their own files at once (maps and Python write from several
// threads): every file ends whole — one writer's complete content — and no temporary remains.
// Under ThreadSanitizer (the tsan preset) this also checks the registry of temporaries for races.
TEST(Output, ConcurrentAtomicWritesAreWholeAndLeaveNoTemporary) {
  const fs::path dir = FreshDir("concurrent");
  constexpr int kThreads = 8;
  constexpr int kRounds = 40;
  auto content = [](int thread, int round) {
    return std::string(4096 + 97 * thread + round, static_cast<char>('a' + thread));
  };
  std::vector<std::thread> threads;
  for (int i = 0; i < kThreads; ++i) {
    threads.emplace_back([&, i] {
      for (int r = 0; r < kRounds; ++r) {
        WriteFileAtomically(dir / "shared.txt", content(i, r));
        WriteFileAtomically(dir / ("own" + std::to_string(i) + ".txt"), content(i, r));
      }
    });
  }
  for (auto& t : threads) t.join();
  const std::string shared = ReadAll(dir / "shared.txt");
  ASSERT_FALSE(shared.empty());
  const int writer = shared[0] - 'a';
  ASSERT_GE(writer, 0);
  ASSERT_LT(writer, kThreads);
  EXPECT_EQ(shared, content(writer, static_cast<int>(shared.size()) - 4096 - 97 * writer));
  for (int i = 0; i < kThreads; ++i) {
    EXPECT_EQ(ReadAll(dir / ("own" + std::to_string(i) + ".txt")), content(i, kRounds - 1));
  }
  EXPECT_EQ(CountEntries(dir), kThreads + 1);
  fs::remove_all(dir);
}

// Temporaries registered by many threads at once are all removed by the interrupt handler: a
// child process registers one per thread, then is killed.
TEST(Output, InterruptRemovesTheTemporariesOfEveryThread) {
  const fs::path dir = FreshDir("interrupt_threads");
  constexpr int kThreads = 16;
  const pid_t child = ::fork();
  ASSERT_GE(child, 0);
  if (child == 0) {
    InstallInterruptHandlers();
    std::atomic<int> registered{0};
    std::vector<std::thread> threads;
    std::vector<std::unique_ptr<PendingTemporary>> guards(kThreads);
    for (int i = 0; i < kThreads; ++i) {
      threads.emplace_back([&, i] {
        const fs::path tmp = dir / (".t" + std::to_string(i) + ".tmp");
        std::ofstream(tmp) << "partial";
        guards[i] = std::make_unique<PendingTemporary>(tmp);
        registered.fetch_add(1);
      });
    }
    for (auto& t : threads) t.join();
    if (registered.load() == kThreads) ::raise(SIGTERM);
    ::_exit(99);  // not reached when the handler runs
  }
  int status = 0;
  ::waitpid(child, &status, 0);
  ASSERT_TRUE(WIFEXITED(status));
  EXPECT_EQ(WEXITSTATUS(status), 128 + SIGTERM);
  EXPECT_EQ(CountEntries(dir), 0);
  fs::remove_all(dir);
}

// A folder that cannot take a file is reported before any work, naming it.
TEST(Output, CheckWritableDirectoryNamesTheFolder) {
  const fs::path dir = FreshDir("writable");
  EXPECT_NO_THROW(CheckWritableDirectory(dir / "new" / "sub"));
  EXPECT_NO_THROW(CheckWritableDirectory(dir));
  EXPECT_EQ(CountEntries(dir), 0);  // nothing created, the probe removed
  std::ofstream(dir / "file") << "x";
  try {
    CheckWritableDirectory(dir / "file" / "sub");
    FAIL() << "a folder below a file was accepted";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find((dir / "file" / "sub").string()), std::string::npos);
  }
  fs::remove_all(dir);
}

TEST(Output, FormatDoubleRoundTrips) {
  for (double v : {0.1, 1.0 / 3.0, 1e-300, -2.5e17, 123456.789}) {
    EXPECT_EQ(std::stod(FormatDouble(v)), v);
  }
  EXPECT_EQ(FormatDouble(0.1), "0.1");
}

TEST(Report, Base64MatchesRfc4648Vectors) {
  // RFC 4648 section 10 test vectors.
  EXPECT_EQ(Base64Encode(""), "");
  EXPECT_EQ(Base64Encode("f"), "Zg==");
  EXPECT_EQ(Base64Encode("fo"), "Zm8=");
  EXPECT_EQ(Base64Encode("foo"), "Zm9v");
  EXPECT_EQ(Base64Encode("foob"), "Zm9vYg==");
  EXPECT_EQ(Base64Encode("fooba"), "Zm9vYmE=");
  EXPECT_EQ(Base64Encode("foobar"), "Zm9vYmFy");
}

TEST(Report, EscapesTextAndEmbedsFigures) {
  const fs::path dir = FreshDir("report");
  WriteFileAtomically(dir / "f.png", "PNGDATA");
  Report report;
  report.title = "a <b> & c";
  ReportSection section;
  section.title = "s";
  section.figures.push_back({"fig", dir / "f.png"});
  section.figures.push_back({"missing", dir / "nope.png"});
  report.sections.push_back(section);
  const std::string html = RenderReportHtml(report);
  EXPECT_NE(html.find("a &lt;b&gt; &amp; c"), std::string::npos);
  EXPECT_NE(html.find("data:image/png;base64," + Base64Encode("PNGDATA")), std::string::npos);
  EXPECT_NE(html.find("nope.png is missing"), std::string::npos);
  fs::remove_all(dir);
}

}  // namespace
}  // namespace rfekit::io
