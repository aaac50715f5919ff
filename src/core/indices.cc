#include "indices.h"

#include <cstdio>

namespace wmr {

namespace {

// The blocks of AxisMetrics a Metrics holds, and the measures of each.
struct Block {
  const char* name;    // "x", "position"
  const char* unit;    // the error's unit
  TextLine line;       // `wmr run`'s line of its measures (kNone: not printed)
  AxisMetrics& (*of)(Metrics&);
  bool axis;           // x, y, theta: metrics.json "axes"
};
const Block kX{"x", "m", TextLine::kX, [](Metrics& m) -> AxisMetrics& { return m.axis[0]; }, true};
const Block kY{"y", "m", TextLine::kY, [](Metrics& m) -> AxisMetrics& { return m.axis[1]; }, true};
const Block kTheta{"theta", "rad", TextLine::kTheta, [](Metrics& m) -> AxisMetrics& { return m.axis[2]; }, true};
const Block kPosition{"position", "m", TextLine::kNone, [](Metrics& m) -> AxisMetrics& { return m.position; }, false};
const Block kHeading{"heading", "rad", TextLine::kNone, [](Metrics& m) -> AxisMetrics& { return m.heading; }, false};
const Block* const kAxisBlocks[] = {&kX, &kY, &kTheta};

enum class Measure { kRmse, kIse, kIae, kMaxAbs, kSettling };

// An AxisMetrics measure of a block: named "<block>_<measure>", at "axes/<axis>/<measure>" or
// "<block>/<measure>" in metrics.json; on an axis line of `wmr run` when the block has one.
IndexInfo Of(const Block& b, Measure k, unsigned outputs) {
  struct Kind {
    const char *key, *label, *text, *unset;
    int at;
    bool verbose_only;
  };
  static const Kind kinds[] = {{"rmse", "RMSE", "rmse %.4g", "", 1, false},
                               {"ise", "ISE", "ise %.4g", "", 2, false},
                               {"iae", "IAE", "iae %.4g", "", 4, true},
                               {"max_abs", "max error", "max |e| %.4g", "", 5, true},
                               {"settling_time", "settling", "settling %.4g s", "settling never", 3, false}};
  const Kind& kind = kinds[static_cast<int>(k)];
  const std::string u = b.unit;
  const std::string units[] = {u, u + "^2 s", u + " s", u, "s"};
  IndexInfo x;
  x.name = std::string(b.name) + "_" + kind.key;
  x.path = (b.axis ? std::string("axes/") : std::string()) + b.name + "/" + kind.key;
  x.column = std::string(k == Measure::kSettling ? "settling" : kind.key) + "_" + b.name;
  x.label = b.axis ? std::string(kind.label) + " " + b.name : std::string(b.name) + " " + kind.label;
  x.phrase = k == Measure::kSettling ? std::string(b.name) + " settling time" : "whole-run " + x.label;
  x.unit = units[static_cast<int>(k)];
  x.outputs = outputs;
  if (k == Measure::kSettling) x.unset = "never";
  if (b.line != TextLine::kNone) x.text = {b.line, kind.at, kind.verbose_only, kind.text, kind.unset, 1};
  const auto of = b.of;
  switch (k) {
    case Measure::kRmse: x.field = [of](Metrics& m) -> IndexField { return &of(m).rmse; }; break;
    case Measure::kIse: x.field = [of](Metrics& m) -> IndexField { return &of(m).ise; }; break;
    case Measure::kIae: x.field = [of](Metrics& m) -> IndexField { return &of(m).iae; }; break;
    case Measure::kMaxAbs: x.field = [of](Metrics& m) -> IndexField { return &of(m).max_abs; }; break;
    case Measure::kSettling: x.field = [of](Metrics& m) -> IndexField { return &of(m).settling_time; }; break;
  }
  return x;
}

// The benchmark's primary index (kPrimaryIndex, metrics.h): metrics.json's "primary" object.
IndexInfo Primary() {
  IndexInfo x;
  x.name = kPrimaryIndex.name;
  x.path = "primary";
  x.column = "primary";
  x.label = kPrimaryIndex.label;
  x.phrase = "primary index";
  x.unit = kPrimaryIndex.unit;
  x.span = Span::kSettled;
  x.outputs = kMetricsJson | kResultsLine | kTable | kReport | kReportTable;
  x.described = true;
  char unset[96];
  std::snprintf(unset, sizeof unset, "primary: %s n/a (the run ended before %g s)", kPrimaryIndex.label,
                kPrimaryIndex.from);
  x.text = {TextLine::kPrimary, 1, false, std::string("primary: ") + kPrimaryIndex.label + " %.4g " + kPrimaryIndex.unit,
            unset, 1};
  x.field = [](Metrics& m) -> IndexField { return &m.primary; };
  return x;
}

// A number of the whole run that is not an error measure (actuation, counts).
IndexInfo Scalar(const char* name, const char* label, const char* unit, unsigned outputs, IndexText text,
                 std::function<IndexField(Metrics&)> field) {
  IndexInfo x;
  x.name = name;
  x.path = x.column = name;
  x.label = x.phrase = label;
  x.unit = unit;
  x.outputs = outputs;
  x.text = std::move(text);
  x.field = std::move(field);
  return x;
}

std::vector<IndexInfo> MakeIndices() {
  constexpr unsigned kJson = kMetricsJson, kLine = kMetricsJson | kResultsLine;
  std::vector<IndexInfo> v = {Primary()};
  // compare's table: the primary, the whole-run position RMSE, then per axis the paper's indices
  v.push_back(Of(kPosition, Measure::kRmse, kLine | kTable | kReport | kReportTable));
  v.back().text = {TextLine::kPosition, 1, false, "position rmse %.4g m (whole run)", "", 1};
  for (Measure k : {Measure::kSettling, Measure::kRmse, Measure::kIse})
    for (const Block* b : kAxisBlocks)
      v.push_back(Of(*b, k, kLine | kTable | (k == Measure::kSettling ? 0u : unsigned{kResultsWindow})));
  // the rest of the report's rankings, in its order
  v.push_back(Of(kHeading, Measure::kRmse, kJson | kReport | kReportTable));
  v.push_back(Of(kPosition, Measure::kSettling, kJson | kReport));
  v.push_back(Scalar("control_effort", "control effort", "N^2 m^2 s", kLine | kReport,
                     {TextLine::kActuation, 2, true, "control effort %.4g N^2 m^2 s", "", 1},
                     [](Metrics& m) -> IndexField { return &m.control_effort; }));
  v.push_back(Scalar("chattering", "chattering", "N m/s", kLine | kReport,
                     {TextLine::kActuation, 1, true, "chattering %.4g N m/s", "", 1},
                     [](Metrics& m) -> IndexField { return &m.chattering; }));
  v.push_back(Scalar("saturation_fraction", "saturation fraction", "", kLine | kReport,
                     {TextLine::kActuation, 3, true, "saturated %.3g %% of steps", "", 100},
                     [](Metrics& m) -> IndexField { return &m.saturation_fraction; }));
  v.push_back(Scalar("saturation_fraction_settled", "saturation fraction from 5 s", "", kJson, {},
                     [](Metrics& m) -> IndexField { return &m.saturation_fraction_settled; }));
  // the rest of metrics.json
  for (const Block* b : kAxisBlocks) v.push_back(Of(*b, Measure::kIae, kJson));
  for (const Block* b : kAxisBlocks) v.push_back(Of(*b, Measure::kMaxAbs, kLine));
  for (Measure k : {Measure::kIse, Measure::kIae, Measure::kMaxAbs}) v.push_back(Of(kPosition, k, kJson));
  for (Measure k : {Measure::kIse, Measure::kIae, Measure::kMaxAbs, Measure::kSettling})
    v.push_back(Of(kHeading, k, kJson));
  v.push_back(Scalar("steps", "physics steps", "", kJson, {}, [](Metrics& m) -> IndexField { return &m.steps; }));
  v.back().integer = true;
  v.back().better = Better::kNone;
  v.push_back(Scalar("simulated_time", "simulated time", "s", kJson, {},
                     [](Metrics& m) -> IndexField { return &m.duration; }));
  v.back().better = Better::kNone;
  return v;
}

}  // namespace

const std::vector<IndexInfo>& Indices() {
  static const std::vector<IndexInfo> list = MakeIndices();
  return list;
}

const IndexInfo* FindIndex(const std::string& name) {
  for (const auto& x : Indices())
    if (x.name == name) return &x;
  return nullptr;
}

std::optional<double> IndexValue(const IndexInfo& index, const Metrics& m) {
  // the field is only read here: the one accessor serves reading and unpickling
  const IndexField f = index.field(const_cast<Metrics&>(m));
  if (auto d = std::get_if<double*>(&f)) return **d;
  if (auto l = std::get_if<long*>(&f)) return static_cast<double>(**l);
  return *std::get<std::optional<double>*>(f);
}

void SetIndex(const IndexInfo& index, Metrics& m, std::optional<double> v) {
  const IndexField f = index.field(m);
  if (auto d = std::get_if<double*>(&f)) **d = v.value_or(0.0);
  else if (auto l = std::get_if<long*>(&f)) **l = static_cast<long>(v.value_or(0.0));
  else *std::get<std::optional<double>*>(f) = v;
}

double SpanStart(const IndexInfo& index) { return index.span == Span::kSettled ? kPrimaryIndex.from : 0.0; }

}  // namespace wmr
