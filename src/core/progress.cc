#include "progress.h"

#include <cmath>

#include <unistd.h>

namespace wmr {

namespace {

std::string Duration(double s) {
  char b[48];
  const long t = std::lround(s);
  if (t >= 3600) std::snprintf(b, sizeof b, "%ld h %02ld min", t / 3600, t / 60 % 60);
  else if (t >= 60) std::snprintf(b, sizeof b, "%ld min %02ld s", t / 60, t % 60);
  else if (s >= 10) std::snprintf(b, sizeof b, "%ld s", t);
  else std::snprintf(b, sizeof b, "%.1f s", s);
  return b;
}

// "3.2 runs/s", or "12 s/run" under one a second
std::string Rate(const std::string& unit, long done, double seconds) {
  char b[64];
  const std::string one = !unit.empty() && unit.back() == 's' ? unit.substr(0, unit.size() - 1) : unit;
  const double rate = done / seconds;
  if (rate >= 1) std::snprintf(b, sizeof b, "%.3g %s/s", rate, unit.c_str());
  else std::snprintf(b, sizeof b, "%.3g s/%s", seconds / done, one.c_str());
  return b;
}

}  // namespace

Progress::Mode Progress::ModeFor(bool quiet) {
  if (quiet) return Mode::kOff;
  return ::isatty(STDERR_FILENO) ? Mode::kTerminal : Mode::kLines;
}

Progress::Progress(std::string what, std::string unit, Mode mode, bool notes, std::FILE* out, double period)
    : what_(std::move(what)), unit_(std::move(unit)), mode_(mode), notes_(notes), out_(out), period_(period),
      t0_(std::chrono::steady_clock::now()) {}

Progress::~Progress() { Finish(); }

double Progress::Elapsed() const {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0_).count();
}

std::string Progress::Line(const std::string& what, const std::string& unit, long done, long total, long failed,
                           double seconds, bool final) {
  std::string s = what + ": " + std::to_string(done) + "/" + std::to_string(total) + " " + unit;
  const bool rate = done > 0 && seconds > 0;
  if (final) {
    s += " in " + Duration(seconds) + (rate ? " (" + Rate(unit, done, seconds) + ")" : "");
    if (done < total) s += ", not finished";
  } else if (total > 0) {
    s += " (" + std::to_string(100 * done / total) + " %)";
    if (rate) s += ", " + Rate(unit, done, seconds) + ", ETA " + Duration((total - done) * seconds / done);
  }
  if (failed > 0) s += ", " + std::to_string(failed) + " failed";
  return s;
}

void Progress::Draw(bool final) {
  const std::string line = Line(what_, unit_, done_, total_, failed_, Elapsed(), final);
  if (mode_ == Mode::kTerminal) {
    std::fprintf(out_, "\r%s\033[K%s", line.c_str(), final ? "\n" : "");
    live_ = !final;
  } else {
    std::fprintf(out_, "%s\n", line.c_str());
  }
  std::fflush(out_);
  last_draw_ = Elapsed();
}

void Progress::Start(long total) {
  total_ = total;
  if (mode_ == Mode::kOff || total <= 0) return;
  std::lock_guard<std::mutex> lock(mutex_);
  started_ = true;
  t0_ = std::chrono::steady_clock::now();
  Draw(false);
}

void Progress::Done(bool failed) {
  const long d = ++done_;
  if (failed) ++failed_;
  if (mode_ == Mode::kOff || !started_) return;
  const double gap = mode_ == Mode::kTerminal ? 0.1 : period_;
  // the last item: the closing line says it (a line file would hold it twice)
  if (d >= total_ ? mode_ == Mode::kLines : Elapsed() - last_draw_ < gap) return;
  std::unique_lock<std::mutex> lock(mutex_, std::try_to_lock);  // another thread draws: skip
  if (lock.owns_lock() && !finished_) Draw(false);
}

void Progress::Note(const std::string& line) {
  if (!WantsNotes()) return;
  std::lock_guard<std::mutex> lock(mutex_);
  std::fprintf(out_, "%s%s\n", live_ ? "\r\033[K" : "", line.c_str());
  live_ = false;
  if (mode_ == Mode::kTerminal && started_ && !finished_) Draw(false);
  std::fflush(out_);
}

void Progress::Finish() {
  if (finished_.exchange(true) || mode_ == Mode::kOff || !started_) return;
  std::lock_guard<std::mutex> lock(mutex_);
  Draw(true);
}

}  // namespace wmr
