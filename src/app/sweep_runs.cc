#include "sweep_runs.h"

#include <fcntl.h>

#include <algorithm>
#include <atomic>
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <memory>
#include <mutex>
#include <string>
#include <thread>

#include "output.h"
#include "pool.h"
#include "runner.h"
#include "simulation.h"

namespace fs = std::filesystem;
using nlohmann::json;

namespace wmr::sweep {

namespace {

class DiscardRows final : public RowSink {
 public:
  void Columns(const std::vector<std::string>&) override {}
  void Rows(const double*, std::size_t) override {}
};

std::string RunName(int draw, const std::string& controller, const std::string& plant) {
  return "draw " + std::to_string(draw) + ", " + controller + " on " + plant;
}

// One run of a sweep. What the closed loop throws (a controller's exception) is a failed run;
// an ExternalError (a model that cannot be opened or compiled now) is tried again and then
// thrown: it is never the run's outcome (simulation.h).
RunResult RunOne(Scenario s, int draw, const std::string& controller_name, const std::string& plant_name) {
  s.controller = controller_name;
  s.plant.type = plant_name;
  RunResult r;
  WithRetries(RunName(draw, controller_name, plant_name), [&] {
    try {
      DiscardRows no_log;  // a line needs the metrics only: memory independent of the run's length
      r = RunScenario(s, nullptr, &no_log);
    } catch (const ExternalError&) {
      throw;
    } catch (const std::exception& e) {
      r = RunResult{};
      r.complete = false;
      r.failure = e.what();
    }
  });
  return r;
}

// One finished run: counted, and with --verbose its line.
void ReportRun(Progress& progress, int draw, const std::string& c, const std::string& p, const RunResult& r) {
  progress.Done(!r.complete);
  if (!progress.WantsNotes()) return;
  char b[96];
  std::snprintf(b, sizeof b, r.complete ? "position rmse %.4g m" : "stopped at t = %.4g s: ",
                r.complete ? r.metrics.position.rmse : r.failure_time);
  progress.Note("sweep: draw " + std::to_string(draw) + " " + c + " " + p + ": " + b + (r.complete ? "" : r.failure));
}

// The first ExternalError of a sweep's runs: the sweep then starts no further run.
class FirstExternalError {
 public:
  bool Seen() const { return seen_; }
  void Note(const ExternalError& e, const std::string& run) {
    std::lock_guard<std::mutex> guard(mutex_);
    if (!seen_) error_ = std::make_unique<ExternalError>(e.cause(), run + ": " + e.what());
    seen_ = true;
  }
  // Throws the error, saying what became of the sweep, if there was one.
  void Throw(long recorded) const {
    if (!error_) return;
    throw ExternalError(error_->cause(), std::string(error_->what()) + "; the sweep stopped with " +
                                             std::to_string(recorded) +
                                             " runs recorded now and none recorded for this error: fix its cause, "
                                             "then run the same command again to resume");
  }

 private:
  std::mutex mutex_;
  std::atomic<bool> seen_{false};
  std::unique_ptr<ExternalError> error_;
};

}  // namespace

void RunTasks(const SweepSpec& spec, const ShardRuns& runs, const std::vector<bool>& done, const BaseSource& source,
              const BaseValues& base, const fs::path& results, int jobs, Progress* progress, SweepOutcome& out) {
  const int fd = ::open(results.c_str(), O_WRONLY | O_APPEND | O_CREAT | O_NOFOLLOW | O_CLOEXEC, 0644);
  std::FILE* f = fd < 0 ? nullptr : ::fdopen(fd, "ab");
  if (!f) {
    if (fd >= 0) ::close(fd);
    throw std::runtime_error("cannot append to " + results.string() + ": " + std::strerror(errno));
  }
  std::mutex io;
  std::atomic<long> ran{0}, failed{0};
  std::atomic<bool> interrupted{false};
  std::string write_error;
  std::atomic<bool> cannot_write{false};
  FirstExternalError external;
  if (progress) progress->Start(static_cast<long>(std::count(done.begin(), done.end(), false)));
  const unsigned threads = jobs > 0 ? static_cast<unsigned>(jobs) : std::thread::hardware_concurrency();
  DrawCache draws(spec, source, base, 2 * std::max(threads, 4u));  // a draw or two per thread
  RunPool(jobs, runs.size(), [&](std::size_t k) {
    if (done[k] || cannot_write || external.Seen()) return;  // a full disk: the remaining work would be lost as well
    if (StopRequested()) {
      interrupted = true;
      return;
    }
    const LineKey key = runs.At(k);
    const std::string &controller = spec.controllers[key.controller], &plant = spec.plants[key.plant];
    RunResult r;
    std::shared_ptr<const DrawCache::Resolved> draw;
    try {
      draw = draws.Get(key.draw);
      r = RunOne(draw->first, key.draw, controller, plant);
    } catch (const ExternalError& e) {
      if (StopRequested()) {  // the retries were cut short: rerun on resume
        interrupted = true;
        return;
      }
      external.Note(e, RunName(key.draw, controller, plant));
      return;
    } catch (const ConfigError& e) {  // validated before: the input changed under the sweep
      external.Note(ExternalError(ExternalError::Cause::kInput, e.what()), RunName(key.draw, controller, plant));
      return;
    }
    if (StopRequested() && !r.complete) {  // interrupted mid-run: not a result; rerun on resume
      interrupted = true;
      return;
    }
    const std::string text =
        Line(spec, key.draw, controller, plant, draw->second, r).dump(-1, ' ', false, json::error_handler_t::replace) + "\n";
    std::lock_guard<std::mutex> guard(io);
    if (std::fwrite(text.data(), 1, text.size(), f) != text.size() || std::fflush(f) != 0) {
      if (write_error.empty()) write_error = "cannot write " + results.string() + ": " + std::strerror(errno);
      cannot_write = true;
    }
    ++ran;
    if (!r.complete) ++failed;
    if (progress) ReportRun(*progress, key.draw, controller, plant, r);
  });
  std::fclose(f);
  if (!write_error.empty()) throw std::runtime_error(write_error);
  external.Throw(ran);
  out.ran = ran;
  out.failed = failed;
  out.interrupted = interrupted;
}

}  // namespace wmr::sweep
