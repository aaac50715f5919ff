// The performance indices of a run, one table (Indices()), like timeseries.csv's base columns
// in runner.cc: one list, so names, labels, units and values cannot fall out of step. Every
// writer iterates it: metrics.json and its window block, a sweep's results.jsonl line, compare's
// table.md / table.csv, `wmr run`'s text, the Python pickle of a Result and `wmr list --json`
// (whose "indices" entry the report tools read). A new index is one entry in indices.cc plus
// its computation in MetricsAccumulator (docs/ADDING_AN_INDEX.md).
#pragma once

#include <functional>
#include <optional>
#include <string>
#include <variant>
#include <vector>

#include "metrics.h"

namespace wmr {

// The part of the run an index covers.
enum class Span {
  kRun,      // the whole run; metrics.json's window block measures it again from the window's start
  kSettled,  // [kPrimaryIndex.from, end]: after the declared settling allowance (the primary index)
};

// The outputs that carry an index, as bits of IndexInfo::outputs. results.jsonl keeps the
// smaller subset it has always written (no IAE; its window has RMSE and ISE only).
enum IndexOutput : unsigned {
  kMetricsJson = 1u << 0,    // metrics.json (and its window block when the span is kRun)
  kResultsLine = 1u << 1,    // a sweep's results.jsonl line
  kResultsWindow = 1u << 2,  // that line's window block
  kTable = 1u << 3,          // compare's table.md and table.csv (a column, in the table's order)
  kReport = 1u << 4,         // the report's rankings (tools/report_lib.py: the primary, then the secondary)
  kReportTable = 1u << 5,    // a column of the report's per-scenario tables (tools/report.py), before the axes
};

// Where `wmr run` prints an index: its line, its place in that line and its piece of text.
enum class TextLine { kNone, kX, kY, kTheta, kPosition, kPrimary, kActuation };
struct IndexText {
  TextLine line = TextLine::kNone;
  int at = 0;                 // the place in the line
  bool verbose_only = false;  // with -v only
  std::string format;         // printf format of the value, e.g. "rmse %.4g"
  std::string unset;          // the text for an unset value, e.g. "settling never"
  double scale = 1;           // the value printed is value * scale (a fraction as per cent)
};

// Which way an index improves; kNone for what a run did rather than how well (its steps).
enum class Better { kLower, kHigher, kNone };

// A pointer to the Metrics field an index is read from (and set by the Python unpickling).
using IndexField = std::variant<double*, std::optional<double>*, long*>;

struct IndexInfo {
  std::string name;    // unique: `wmr list --json`, the pickle, the tools
  std::string path;    // its place in metrics.json and results.jsonl, '/'-separated ("axes/x/rmse")
  std::string column;  // table.csv's column name (used with kTable)
  std::string label;   // short, for table headers ("RMSE x")
  std::string phrase;  // in a sentence ("whole-run position RMSE")
  std::string unit;    // "" for a fraction or a count
  Better better = Better::kLower;
  Span span = Span::kRun;
  unsigned outputs = 0;
  bool integer = false;    // a count: written as a JSON integer
  bool described = false;  // written as {name, unit, value, from}, so a reader finds its definition
  std::string unset = "n/a";  // a table cell for an unset value ("never" for a settling time)
  IndexText text;
  std::function<IndexField(Metrics&)> field;
};

// Every index, in the compare table's column order (the primary first).
const std::vector<IndexInfo>& Indices();
// The index of that name; null when there is none.
const IndexInfo* FindIndex(const std::string& name);
// The value of `index` in `m`; unset when the run has none (never settled, ended before it starts).
std::optional<double> IndexValue(const IndexInfo& index, const Metrics& m);
// Sets the field of `index` in `m` (an unset value into a plain number is 0).
void SetIndex(const IndexInfo& index, Metrics& m, std::optional<double> v);
// The start [s] of the part of the run an index covers: 0 or kPrimaryIndex.from.
double SpanStart(const IndexInfo& index);

}  // namespace wmr
