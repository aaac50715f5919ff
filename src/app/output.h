// Run directories: timeseries.csv, metrics.json and scenario.yaml, written into a staging
// folder beside the target and renamed into place, so a reader never sees a half-written run.
#pragma once

#include <nlohmann/json_fwd.hpp>
#include <string>
#include <vector>

#include "indices.h"
#include "runner.h"
#include "scenario.h"

namespace wmr {

// Writes `text` to `path` through a fresh temporary file beside it, renamed into place: a reader
// sees the old file or the whole new one, and a symlink at the temporary name is never followed.
// Throws std::runtime_error naming the path and the cause.
void WriteFileAtomic(const std::string& path, const std::string& text);

// CSV with a header row; numbers in shortest round-trip form.
std::string FormatCsv(const RunResult& r);
// metrics.json text. The "timing" object (wall time, real-time factor) is the only part that
// differs between two runs of the same scenario.
std::string FormatMetricsJson(const Scenario& s, const RunResult& r);
// One index's JSON value in `m` (indices.h): a number, null when unset or not finite, an integer
// for a count; a described index (the primary) as {name, unit, value, from}.
nlohmann::json IndexJson(const IndexInfo& index, const Metrics& m);
// Every index that `output` (an IndexOutput bit) carries into `into` at its path; `window`: a
// window block, which holds the indices of the whole run's span only.
void PutIndices(nlohmann::json& into, const Metrics& m, unsigned output, bool window);

// Streams timeseries.csv to `path` as Simulate hands over its log (the same bytes FormatCsv
// gives), so a run's memory does not grow with its length. Columns named in `keep` are also
// kept in memory (compare's plant-gap table needs x, y, theta). I/O errors are remembered and
// thrown by Close().
class CsvFileWriter final : public RowSink {
 public:
  CsvFileWriter(std::string path, std::vector<std::string> keep = {});
  ~CsvFileWriter() override;
  CsvFileWriter(const CsvFileWriter&) = delete;
  CsvFileWriter& operator=(const CsvFileWriter&) = delete;

  void Columns(const std::vector<std::string>& names) override;
  void Rows(const double* rows, std::size_t n_rows) override;
  // Flushes and closes; throws std::runtime_error on any write error.
  void Close();
  // The kept columns as a RunResult's columns and rows.
  void MoveKeptInto(RunResult& r);

 private:
  void Flush();
  std::string path_;
  std::vector<std::string> keep_names_, kept_columns_;
  std::vector<std::size_t> keep_index_;
  std::vector<double> kept_;
  std::size_t n_cols_ = 0;
  static constexpr std::size_t kFlushBytes = std::size_t{1} << 18;
  std::string buffer_;
  int fd_ = -1;
  int error_ = 0;  // errno of the first failed write
};

// scenario.yaml, metrics.json and the output marker into the existing directory `dir`
// (timeseries.csv is the CsvFileWriter's). Throws std::runtime_error.
void WriteRunFiles(const std::string& dir, const Scenario& s, const RunResult& r);

}  // namespace wmr
