// Progress lines (progress.h): what is printed in each mode, without timing anything.
#include "progress.h"

#include <gtest/gtest.h>

#include <cstdio>
#include <string>
#include <thread>
#include <vector>

namespace wmr {
namespace {

// Everything a Progress writes, run through `use`.
template <class F>
std::string Output(Progress::Mode mode, bool notes, F use) {
  std::FILE* f = std::tmpfile();
  {
    Progress p("sweep", "runs", mode, notes, f, 1e9);  // a period no test reaches: lines at start and end
    use(p);
  }
  std::string s(static_cast<std::size_t>(std::ftell(f)), '\0');
  std::rewind(f);
  s.resize(std::fread(s.data(), 1, s.size(), f));
  std::fclose(f);
  return s;
}

int Count(const std::string& s, const std::string& what) {
  int n = 0;
  for (auto i = s.find(what); i != std::string::npos; i = s.find(what, i + 1)) ++n;
  return n;
}

TEST(Progress, LineSaysDoneTotalRateAndEta) {
  EXPECT_EQ(Progress::Line("sweep", "runs", 120, 2000, 0, 40.0, false), "sweep: 120/2000 runs (6 %), 3 runs/s, ETA 10 min 27 s");
  EXPECT_EQ(Progress::Line("bench", "parts", 2, 9, 0, 30.0, false), "bench: 2/9 parts (22 %), 15 s/part, ETA 1 min 45 s");
  EXPECT_EQ(Progress::Line("sweep", "runs", 2000, 2000, 3, 4000.0, true), "sweep: 2000/2000 runs in 1 h 06 min (2 s/run), 3 failed");
  EXPECT_EQ(Progress::Line("compare", "runs", 3, 8, 0, 2.5, true), "compare: 3/8 runs in 2.5 s (1.2 runs/s), not finished");
  EXPECT_EQ(Progress::Line("video", "frames", 0, 100, 0, 0.0, false), "video: 0/100 frames (0 %)");
}

TEST(Progress, LogLinesAtTheStartAndTheEndOnly) {
  const std::string s = Output(Progress::Mode::kLines, false, [](Progress& p) {
    p.Start(3);
    for (int i = 0; i < 3; ++i) p.Done(i == 1);
  });
  EXPECT_EQ(Count(s, "\n"), 2) << s;
  EXPECT_EQ(s.rfind("sweep: 0/3 runs (0 %)\n", 0), 0u) << s;
  EXPECT_NE(s.find("sweep: 3/3 runs in "), std::string::npos) << s;
  EXPECT_NE(s.find(", 1 failed\n"), std::string::npos) << s;
  EXPECT_EQ(s.find('\r'), std::string::npos);
}

TEST(Progress, TerminalLineRedrawnInPlaceAndEndedOnce) {
  const std::string s = Output(Progress::Mode::kTerminal, false, [](Progress& p) {
    p.Start(2);
    p.Done();
    p.Done();
    p.Finish();
    p.Finish();  // idempotent
  });
  EXPECT_EQ(s.rfind("\rsweep: 0/2 runs (0 %)\033[K", 0), 0u) << s;
  EXPECT_EQ(Count(s, "\n"), 1) << s;
  EXPECT_EQ(s.back(), '\n');
  EXPECT_NE(s.find("\rsweep: 2/2 runs in "), std::string::npos) << s;
}

TEST(Progress, NotesAboveTheLiveLineOnlyWhenAsked) {
  const auto notes = [](Progress& p) {
    p.Start(1);
    p.Note("compare: a/b/c: rmse x 1");
    p.Done();
  };
  const std::string with = Output(Progress::Mode::kTerminal, true, notes);
  EXPECT_NE(with.find("\r\033[Kcompare: a/b/c: rmse x 1\n\rsweep: 0/1 runs"), std::string::npos) << with;
  EXPECT_EQ(Output(Progress::Mode::kTerminal, false, notes).find("rmse"), std::string::npos);
}

TEST(Progress, OffPrintsNothingAndNothingStartedPrintsNothing) {
  EXPECT_EQ(Output(Progress::Mode::kOff, true, [](Progress& p) {
              p.Start(5);
              p.Note("x");
              for (int i = 0; i < 5; ++i) p.Done();
            }),
            "");
  EXPECT_EQ(Output(Progress::Mode::kLines, false, [](Progress& p) { p.Start(0); }), "");  // a resumed sweep, all done
}

TEST(Progress, DoneFromManyThreadsCountsEveryItem) {
  const std::string s = Output(Progress::Mode::kTerminal, false, [](Progress& p) {
    p.Start(4000);
    std::vector<std::thread> threads;
    for (int t = 0; t < 4; ++t)
      threads.emplace_back([&p] {
        for (int i = 0; i < 1000; ++i) p.Done();
      });
    for (auto& t : threads) t.join();
  });
  EXPECT_NE(s.find("sweep: 4000/4000 runs in "), std::string::npos) << s;
}

}  // namespace
}  // namespace wmr
