// Progress reporting: plain lines for logs at each 10 % step, a bar on a terminal.
#include <gtest/gtest.h>

#include <chrono>
#include <cstdio>
#include <string>
#include <thread>
#include <vector>

#include "hydroarc/io/progress.hpp"

using hydroarc::Progress;

namespace {
std::string readAll(std::FILE* f) {
  std::rewind(f);
  std::string s;
  char buf[256];
  while (std::fgets(buf, sizeof buf, f) != nullptr) s += buf;
  return s;
}
int count(const std::string& s, const std::string& what) {
  int n = 0;
  for (auto p = s.find(what); p != std::string::npos; p = s.find(what, p + 1)) ++n;
  return n;
}
}  // namespace

TEST(Progress, PlainLinesAtEachTenthThenAFinalLine) {
  std::FILE* f = std::tmpfile();
  ASSERT_NE(f, nullptr);
  {
    Progress p("compare", 40, f, 0);
    std::vector<std::thread> workers;
    for (int w = 0; w < 4; ++w) {
      workers.emplace_back([&p] {
        for (int i = 0; i < 10; ++i) p.advance();
      });
    }
    for (auto& t : workers) t.join();
  }
  const std::string s = readAll(f);
  std::fclose(f);
  EXPECT_EQ(count(s, "\n"), 10) << s;  // 9 intermediate deciles + the final line
  EXPECT_EQ(count(s, "left"), 9) << s;
  EXPECT_NE(s.find("compare: 40/40 done in"), std::string::npos) << s;
  EXPECT_EQ(s.find('\r'), std::string::npos);
}

TEST(Progress, APlainLineAtLeastEveryIntervalBetweenTenths) {
  // A long campaign moves less than 10 % in hours: a line per interval anyway.
  std::FILE* f = std::tmpfile();
  ASSERT_NE(f, nullptr);
  {
    Progress p("campaign", 1000, f, 0);
    p.setLogInterval(std::chrono::milliseconds(500));
    p.advance();  // 0.1 %, before the interval: silent
    std::this_thread::sleep_for(std::chrono::milliseconds(700));
    p.advance();  // still in the first tenth, but an interval has passed
    p.advance();  // at once after: silent again
  }
  const std::string s = readAll(f);
  std::fclose(f);
  EXPECT_EQ(count(s, "campaign: 2/1000 (0%)"), 1) << s;
  EXPECT_EQ(count(s, "\n"), 2) << s;  // that line and the final one
  EXPECT_NE(s.find("campaign: 3/1000 done in"), std::string::npos) << s;
  EXPECT_EQ(Progress::kLogInterval, std::chrono::seconds(10));
}

TEST(Progress, TerminalBarRedrawsInPlace) {
  std::FILE* f = std::tmpfile();
  ASSERT_NE(f, nullptr);
  {
    Progress p("tune", 3, f, 1);
    for (int i = 0; i < 3; ++i) p.advance();
  }
  const std::string s = readAll(f);
  std::fclose(f);
  EXPECT_NE(s.find('\r'), std::string::npos);
  EXPECT_NE(s.find("[##############################] 3/3 100%"), std::string::npos) << s;
  EXPECT_EQ(count(s, "\n"), 1);
}

TEST(Progress, FormatsDurations) {
  EXPECT_EQ(Progress::formatSeconds(4.4), "4s");
  EXPECT_EQ(Progress::formatSeconds(65), "1m05s");
  EXPECT_EQ(Progress::formatSeconds(3725), "1h02m");
  EXPECT_EQ(Progress::formatSeconds(-1), "?");
}
