// Progress of long work (sweep, compare, bench, a video) on stderr: done/total, rate and ETA.
//
// On a terminal one live line, redrawn in place (carriage return) at most ten times a second;
// otherwise (a log file, a pipe) a line at the first item, every `period` seconds and at the
// end. Off with --quiet. Notes (--verbose: one line per finished run) print on their own line
// above the live one. Done() is thread-safe and costs an atomic add and a clock read (none when
// off): nothing next to a run or a rendered frame (`wmr bench` measures it).
#pragma once

#include <atomic>
#include <chrono>
#include <cstdio>
#include <mutex>
#include <string>

namespace wmr {

class Progress {
 public:
  enum class Mode { kOff, kTerminal, kLines };
  // kOff when quiet, kTerminal when stderr is a terminal, else kLines.
  static Mode ModeFor(bool quiet);

  // what: "sweep"; unit: "runs". notes: print Note()s (--verbose).
  Progress(std::string what, std::string unit, Mode mode, bool notes = false, std::FILE* out = stderr,
           double period = 5.0);
  ~Progress();  // Finish()
  Progress(const Progress&) = delete;
  Progress& operator=(const Progress&) = delete;

  void Start(long total);                 // the work's size, once known (0: nothing is shown)
  void Done(bool failed = false);         // one item finished
  bool WantsNotes() const { return notes_ && mode_ != Mode::kOff; }
  void Note(const std::string& line);     // printed when WantsNotes()
  void Finish();                          // the closing line; idempotent

  // The status line after `done` of `total` items in `seconds` (the tests' and the bench's view).
  static std::string Line(const std::string& what, const std::string& unit, long done, long total, long failed,
                          double seconds, bool final);

 private:
  void Draw(bool final);  // with mutex_ held
  double Elapsed() const;

  std::string what_, unit_;
  Mode mode_;
  bool notes_;
  std::FILE* out_;
  double period_;
  std::atomic<long> total_{0}, done_{0}, failed_{0};
  std::atomic<bool> started_{false}, finished_{false};
  std::mutex mutex_;
  std::chrono::steady_clock::time_point t0_;
  std::atomic<double> last_draw_{-1e9};
  bool live_ = false;  // a live line is on the terminal (Note clears it first)
};

}  // namespace wmr
