// The only place that knows the scenario file format. One visitor per struct lists its keys
// once; the Reader parses and checks them, the Writer emits them, so the two cannot drift.
#include "scenario_yaml.h"

#include <yaml-cpp/eventhandler.h>
#include <yaml-cpp/yaml.h>

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <charconv>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <functional>
#include <limits>
#include <map>
#include <set>
#include <sstream>

#include "controller_registry.h"
#include "numeric_text.h"
#include "sweep_spec.h"

namespace wmr {

// ---------------------------------------------------------------------------------------------
// problems

std::string Problem::ToString() const {
  std::string s = file;
  if (line > 0) s += ":" + std::to_string(line);
  s += ": ";
  if (!key.empty()) s += key + ": ";
  return s + message;
}

namespace {
std::string JoinProblems(const std::vector<Problem>& ps) {
  std::string s;
  for (const auto& p : ps) s += (s.empty() ? "" : "\n") + p.ToString();
  return s;
}
}  // namespace

namespace {
// Set once, by a static initializer of the app layer; constant-initialized, so it is null
// before any dynamic initialization runs.
ModelCheck g_model_check = nullptr;
}  // namespace

void SetModelCheck(ModelCheck check) { g_model_check = check; }

ConfigError::ConfigError(std::vector<Problem> problems)
    : std::runtime_error(JoinProblems(problems)), problems_(std::move(problems)) {}

long StepRatio(double period, double step) {
  if (!(period > 0) || !(step > 0)) return 0;
  const double r = period / step;
  // beyond 2^52 doubles are not whole-number exact and the cast to long would overflow
  if (!(r <= 0x1p52)) return 0;
  const double n = std::round(r);
  if (n < 1 || std::abs(r - n) > 1e-9 * n) return 0;
  return static_cast<long>(n);
}

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

// Shortest decimal that parses back to the same double.
std::string FormatDouble(double v) {
  if (std::isinf(v)) return v > 0 ? ".inf" : "-.inf";
  if (std::isnan(v)) return ".nan";
  std::string s = ShortestDouble(v);
  // keep it a float in YAML's eyes when it looks like an integer
  if (s.find_first_of(".eEn") == std::string::npos) s += ".0";
  return s;
}

// Strict UTF-8: no overlong forms, surrogates or code points above U+10FFFF (strings end up
// in JSON and file names, which need valid text).
bool ValidUtf8(const std::string& s) {
  const auto* p = reinterpret_cast<const unsigned char*>(s.data());
  const auto* end = p + s.size();
  while (p < end) {
    const unsigned c = *p;
    int n;
    unsigned cp;
    if (c < 0x80) { ++p; continue; }
    if (c >= 0xc2 && c <= 0xdf) { n = 1; cp = c & 0x1f; }
    else if (c >= 0xe0 && c <= 0xef) { n = 2; cp = c & 0x0f; }
    else if (c >= 0xf0 && c <= 0xf4) { n = 3; cp = c & 0x07; }
    else return false;
    if (end - p <= n) return false;
    for (int k = 1; k <= n; ++k) {
      if ((p[k] & 0xc0) != 0x80) return false;
      cp = (cp << 6) | (p[k] & 0x3f);
    }
    if ((n == 2 && cp < 0x800) || (n == 3 && cp < 0x10000) || cp > 0x10ffff || (cp >= 0xd800 && cp <= 0xdfff))
      return false;
    p += n + 1;
  }
  return true;
}

// Strings end up in JSON, CSV and paths (where a NUL byte would cut them short).
std::string TextProblem(const std::string& s) {
  if (!ValidUtf8(s)) return "not valid UTF-8";
  if (s.find('\0') != std::string::npos) return "must not contain a NUL byte";
  return {};
}

// Scenario and sweep names become directory names. Empty when `n` is fine.
std::string NameProblem(const std::string& n) {
  if (n.empty()) return "must not be empty (it names the output directory)";
  if (n.size() > 100) return "must be at most 100 bytes (it names the output directory), got " + std::to_string(n.size());
  if (!ValidUtf8(n)) return "not valid UTF-8";
  if (n.find_first_of("/\\") != std::string::npos) return "must not contain '/' or '\\' (it names the output directory)";
  if (n[0] == '.') return "must not start with '.' (it names the output directory)";
  if (n.find("..") != std::string::npos) return "must not contain '..' (it names the output directory)";
  for (unsigned char c : n)
    if (c < 0x20 || c == 0x7f) return "must not contain control characters";
  return {};
}

// Whole numbers must be plain decimal: yaml-cpp (like YAML 1.1) reads 010 as octal 8 and 0x1F
// as hex, which a reader of the file would not expect.
bool IsDecimal(const std::string& s, bool allow_minus) {
  std::size_t i = allow_minus && !s.empty() && s[0] == '-' ? 1 : 0;
  if (i == s.size()) return false;
  if (s[i] == '0' && i + 1 != s.size()) return false;  // leading zero
  for (; i < s.size(); ++i)
    if (s[i] < '0' || s[i] > '9') return false;
  return true;
}

// Floats as yaml-cpp reads them (decimal only: 0x10 fails), except a leading zero before a digit
// (010), which a YAML 1.1 reader takes as octal.
bool LeadingZero(const YAML::Node& n) {
  if (!n.IsScalar()) return false;
  const std::string& t = n.Scalar();
  const std::size_t i = !t.empty() && (t[0] == '+' || t[0] == '-') ? 1 : 0;
  return i + 1 < t.size() && t[i] == '0' && t[i + 1] >= '0' && t[i + 1] <= '9';
}
bool DecodeDouble(const YAML::Node& n, double& x) {
  return n.IsScalar() && !LeadingZero(n) && YAML::convert<double>::decode(n, x);
}

// A count for a message: whole below 1e15, else in exponent form.
std::string FormatCount(double n) {
  if (n < 1e15) return std::to_string(static_cast<long long>(std::floor(n)));
  return ShortestDouble(n);
}

struct Range {
  double lo = -kInf, hi = kInf;
  bool lo_open = false, hi_open = false;
  bool allow_inf = false;
};
Range Any() { return {}; }
Range Positive() { return {0, kInf, true, false}; }
Range NonNegative() { return {0, kInf, false, false}; }
Range OpenUnit() { return {0, 1, true, true}; }
Range AtLeastOne() { return {1, kInf, false, false}; }
Range PositiveOrInf() { return {0, kInf, true, false, true}; }
Range Fps() { return {0, 1000, true, false}; }

std::string Describe(const Range& r) {
  std::string s;
  if (r.lo > -kInf) s += std::string(r.lo_open ? "> " : ">= ") + FormatDouble(r.lo);
  if (r.hi < kInf) s += (s.empty() ? "" : " and ") + std::string(r.hi_open ? "< " : "<= ") + FormatDouble(r.hi);
  return s;
}

template <class E>
using Names = std::vector<std::pair<const char*, E>>;

const Names<RefKind> kRefKinds = {{"line", RefKind::kLine},
                                  {"sine", RefKind::kSine},
                                  {"circle", RefKind::kCircle},
                                  {"lemniscate", RefKind::kLemniscate},
                                  {"waypoints", RefKind::kWaypoints}};
const Names<Constraint> kConstraints = {{"exact", Constraint::kExact},
                                        {"as_printed", Constraint::kAsPrinted}};
const Names<Axis> kAxes = {{"x", Axis::kX}, {"y", Axis::kY}, {"theta", Axis::kTheta}};
const Names<DisturbanceKind> kDistKinds = {{"constant", DisturbanceKind::kConstant},
                                           {"sines", DisturbanceKind::kSines},
                                           {"random_sines", DisturbanceKind::kRandomSines}};
const Names<SwitchKind> kSwitchKinds = {{"sign", SwitchKind::kSign}, {"tanh", SwitchKind::kTanh}};
const Names<FtdoDiscretization> kDiscretizations = {
    {"euler", FtdoDiscretization::kEuler}, {"homogeneous", FtdoDiscretization::kHomogeneous}};
const Names<bool> kFunctions = {{"sin", false}, {"cos", true}};

// ---------------------------------------------------------------------------------------------
// the document, before anything reads it

// Thrown by LoadBounded: where the count passed kMaxYamlNodes, and whether aliases were involved.
struct TooManyNodes {
  int line;
  bool aliases;
  std::string Message() const {
    return aliases ? "the document expands to more than " + std::to_string(kMaxYamlNodes) + " nodes (YAML aliases)"
                   : "the document has more than " + std::to_string(kMaxYamlNodes) + " nodes";
  }
};

// Counts the nodes of the first document as a reader expands them: an alias counts its whole
// anchored subtree again (yaml-cpp shares it, but every walk over the tree visits it each time,
// so a small file of nested aliases is a memory and time bomb).
class NodeCounter : public YAML::EventHandler {
 public:
  void OnDocumentStart(const YAML::Mark&) override {}
  void OnDocumentEnd() override {}
  void OnNull(const YAML::Mark& m, YAML::anchor_t a) override { Leaf(m, a); }
  void OnScalar(const YAML::Mark& m, const std::string&, YAML::anchor_t a, const std::string&) override { Leaf(m, a); }
  void OnAlias(const YAML::Mark& m, YAML::anchor_t a) override {
    aliases_ = true;
    Add(m, a < size_.size() && size_[a] > 0 ? size_[a] : 1);
  }
  void OnSequenceStart(const YAML::Mark& m, const std::string&, YAML::anchor_t a, YAML::EmitterStyle::value) override {
    Open(m, a);
  }
  void OnSequenceEnd() override { Close(); }
  void OnMapStart(const YAML::Mark& m, const std::string&, YAML::anchor_t a, YAML::EmitterStyle::value) override {
    Open(m, a);
  }
  void OnMapEnd() override { Close(); }

 private:
  void Add(const YAML::Mark& m, std::size_t n) {
    total_ += n;  // both terms <= kMaxYamlNodes: no overflow
    if (total_ > kMaxYamlNodes) throw TooManyNodes{m.line + 1, aliases_};
  }
  void Anchor(YAML::anchor_t a, std::size_t n) {
    if (a == YAML::NullAnchor) return;
    if (a >= size_.size()) size_.resize(a + 1, 0);
    size_[a] = n;
  }
  void Leaf(const YAML::Mark& m, YAML::anchor_t a) {
    Add(m, 1);
    Anchor(a, 1);
  }
  void Open(const YAML::Mark& m, YAML::anchor_t a) {
    Add(m, 1);
    open_.push_back({a, total_ - 1});
  }
  void Close() {
    if (open_.empty()) return;
    const auto [a, start] = open_.back();
    open_.pop_back();
    Anchor(a, total_ - start);
  }

  std::size_t total_ = 0;
  bool aliases_ = false;
  std::vector<std::size_t> size_;  // by anchor id: expanded node count
  std::vector<std::pair<YAML::anchor_t, std::size_t>> open_;
};

// YAML::Load with the expansion bounded first. Throws YAML::ParserException or TooManyNodes.
YAML::Node LoadBounded(const std::string& text) {
  {
    std::stringstream in(text);
    YAML::Parser parser(in);
    NodeCounter counter;
    parser.HandleNextDocument(counter);  // YAML::Load reads the first document only, too
  }
  return YAML::Load(text);
}

// Walks the loaded tree as a reader would (an alias once per reference, iteratively: no deep
// recursion) and reports duplicate mapping keys, which yaml-cpp keeps (a lookup sees the
// first, iteration both). False when the walk passes kMaxYamlNodes (possible only after
// overrides edited a shared node).
using Report = std::function<void(const std::string& path, const YAML::Mark& mark, const std::string& msg)>;
bool WalkTree(const YAML::Node& root, const std::string& root_path, const Report& report) {
  // paths are rebuilt only for a report: a cycle of aliases is as deep as the budget
  struct Step {
    std::size_t parent;
    std::string label;  // ".key" or "[i]"
  };
  std::vector<Step> steps{{0, root_path}};
  auto path_of = [&](std::size_t i) {
    std::vector<const std::string*> labels;
    for (; i != 0; i = steps[i].parent) labels.push_back(&steps[i].label);
    std::string p = steps[0].label;
    for (auto it = labels.rbegin(); it != labels.rend(); ++it) p += **it;
    return p.size() > 0 && p[0] == '.' ? p.substr(1) : p;
  };
  std::vector<std::pair<YAML::Node, std::size_t>> todo{{root, 0}};  // node, its step
  std::set<std::pair<int, int>> maps_seen;  // by position: an alias shares its anchor's node
  while (!todo.empty()) {
    const YAML::Node n = todo.back().first;
    const std::size_t at = todo.back().second;
    todo.pop_back();
    auto push = [&](const YAML::Node& c, std::string label) {
      if (steps.size() >= kMaxYamlNodes) return false;
      steps.push_back({at, std::move(label)});
      todo.emplace_back(c, steps.size() - 1);
      return true;
    };
    if (n.IsSequence()) {
      std::size_t i = 0;
      for (auto c = n.begin(); c != n.end(); ++c)
        if (!push(*c, "[" + std::to_string(i++) + "]")) return false;
    } else if (n.IsMap()) {
      const YAML::Mark mark = n.Mark();
      const bool check = report && (mark.line < 0 || maps_seen.insert({mark.line, mark.column}).second);
      std::map<std::string, int> first;  // key -> line
      for (auto p = n.begin(); p != n.end(); ++p) {
        const YAML::Node k = p->first;
        if (!push(k, "." + k.Scalar()) || !push(p->second, "." + k.Scalar())) return false;
        if (check && (k.IsScalar() || k.IsNull())) {
          const auto [f, fresh] = first.emplace(k.Scalar(), k.Mark().line + 1);
          if (!fresh) report(path_of(steps.size() - 1), k.Mark(), "duplicate key (first at line " + std::to_string(f->second) + ")");
        }
      }
    }
  }
  return true;
}

// ---------------------------------------------------------------------------------------------
// reading

struct Ctx {
  std::string file;
  std::vector<Problem> problems;
  std::map<std::string, std::string> overrides;  // dotted path -> "KEY=VALUE"
  std::map<std::string, std::string> created;    // mapping keys an override added -> "KEY=VALUE"
  std::map<std::string, int> lines;              // dotted path -> 1-based line

  void Add(const std::string& path, const YAML::Node* node, const std::string& msg) {
    Problem p{file, 0, path, msg};
    // a problem at or under an overridden path, or at a key an override created, is the override's
    auto under = [&](const std::string& k) {
      return path == k || path.rfind(k + ".", 0) == 0 || path.rfind(k + "[", 0) == 0;
    };
    for (const auto* origins : {&overrides, &created}) {
      for (const auto& [k, origin] : *origins) {
        if (under(k)) {
          p.file = "--set " + origin;
          Add(std::move(p));
          return;
        }
      }
    }
    if (node && node->Mark().line >= 0) p.line = node->Mark().line + 1;
    else if (auto it = lines.find(path); it != lines.end()) p.line = it->second;
    Add(std::move(p));
  }
  void Add(Problem p) { problems.push_back(std::move(p)); }
  int LineOf(const std::string& path) const {
    auto it = lines.find(path);
    return it == lines.end() ? 0 : it->second;
  }
};

class Reader {
 public:
  Reader(Ctx& ctx, const YAML::Node& node, std::string path)
      : ctx_(ctx), node_(node), path_(std::move(path)) {
    if (node_.IsDefined() && !node_.IsNull() && !node_.IsMap()) {
      ctx_.Add(path_.empty() ? "(document)" : path_, &node_, "expected a mapping of keys");
      ok_ = false;
    }
  }

  void Num(const char* key, double& v, Range r, const char* /*unit*/ = "") {
    YAML::Node n;
    if (!Get(key, n)) return;
    double x;
    if (!DecodeDouble(n, x)) {
      Bad(key, n, "expected a number, got " + Show(n) + (LeadingZero(n) ? " (leading zeros read as octal in YAML 1.1)" : ""));
      return;
    }
    if (std::isnan(x) || (std::isinf(x) && !r.allow_inf)) {
      Bad(key, n, "must be a finite number, got " + n.Scalar());
      return;
    }
    const bool lo_ok = r.lo_open ? x > r.lo : x >= r.lo;
    const bool hi_ok = r.hi_open ? x < r.hi : x <= r.hi;
    if (!lo_ok || !hi_ok) {
      Bad(key, n, "must be " + Describe(r) + ", got " + n.Scalar());
      return;
    }
    v = x;
  }
  void Int(const char* key, int& v, int lo, int hi) {
    YAML::Node n;
    if (!Get(key, n)) return;
    long long x = 0;
    if (!n.IsScalar() || !IsDecimal(n.Scalar(), true)) {
      Bad(key, n, NotDecimal(n, "expected a whole number, got "));
      return;
    }
    const std::string& t = n.Scalar();
    if (std::from_chars(t.data(), t.data() + t.size(), x).ec != std::errc() || x < lo || x > hi) {
      Bad(key, n, "must be between " + std::to_string(lo) + " and " + std::to_string(hi) +
                      ", got " + n.Scalar());
      return;
    }
    v = static_cast<int>(x);
  }
  void Seed(const char* key, std::uint64_t& v) {
    YAML::Node n;
    if (!Get(key, n)) return;
    unsigned long long x = 0;
    if (!n.IsScalar() || n.Scalar().find('-') != std::string::npos || !IsDecimal(n.Scalar(), false)) {
      const std::string negative = "expected a non-negative whole number, got ";
      Bad(key, n, n.IsScalar() && n.Scalar().find('-') != std::string::npos ? negative + Show(n) : NotDecimal(n, negative));
      return;
    }
    const std::string& t = n.Scalar();
    if (std::from_chars(t.data(), t.data() + t.size(), x).ec != std::errc()) {
      Bad(key, n, "must be at most " + std::to_string(std::numeric_limits<std::uint64_t>::max()) + ", got " + t);
      return;
    }
    v = x;
  }
  void Bool(const char* key, bool& v) {
    YAML::Node n;
    if (!Get(key, n)) return;
    bool x;
    if (!n.IsScalar() || !YAML::convert<bool>::decode(n, x)) {
      Bad(key, n, "expected true or false, got " + Show(n));
      return;
    }
    v = x;
  }
  void Str(const char* key, std::string& v) {
    YAML::Node n;
    if (!Get(key, n)) return;
    if (!n.IsScalar()) {
      Bad(key, n, "expected a string, got " + Show(n));
      return;
    }
    if (const std::string why = TextProblem(n.Scalar()); !why.empty()) {
      Bad(key, n, why);
      return;
    }
    v = n.Scalar();
  }
  template <class E>
  void Enum(const char* key, E& v, const Names<E>& names) {
    YAML::Node n;
    if (!Get(key, n)) return;
    if (n.IsScalar())
      for (const auto& [name, value] : names)
        if (n.Scalar() == name) {
          v = value;
          return;
        }
    std::string valid;
    for (const auto& nv : names) valid += (valid.empty() ? "" : ", ") + std::string(nv.first);
    Bad(key, n, "expected one of " + valid + ", got " + Show(n));
  }
  template <class F>
  void Map(const char* key, F&& f) {
    YAML::Node n;
    if (!Get(key, n)) return;
    Reader sub(ctx_, n, Child(key));
    if (!sub.ok_) return;
    f(sub);
    sub.Finish();
  }
  template <class T, class F>
  void List(const char* key, std::vector<T>& v, F&& f) {
    YAML::Node n;
    if (!Get(key, n)) return;
    if (n.IsNull()) {
      v.clear();
      return;
    }
    if (!n.IsSequence()) {
      Bad(key, n, "expected a list, got " + Show(n));
      return;
    }
    v.clear();
    for (std::size_t i = 0; i < n.size(); ++i) {
      T item{};
      const std::string p = Child(key) + "[" + std::to_string(i) + "]";
      Reader sub(ctx_, n[i], p);
      if (n[i].IsDefined() && n[i].Mark().line >= 0) ctx_.lines[p] = n[i].Mark().line + 1;
      if (!sub.ok_) continue;
      f(sub, item);
      sub.Finish();
      v.push_back(std::move(item));
    }
  }
  // A list of scalars (strings kept as written).
  bool Scalars(const char* key, std::vector<std::string>& v) {
    YAML::Node n;
    if (!Get(key, n)) return false;
    if (!n.IsSequence()) {
      Bad(key, n, "expected a list, got " + Show(n));
      return false;
    }
    v.clear();
    for (std::size_t i = 0; i < n.size(); ++i) {
      const YAML::Node item = n[i];
      if (!item.IsScalar()) {
        ctx_.Add(Child(key) + "[" + std::to_string(i) + "]", &item, "expected a value, got " + Show(item));
        return false;
      }
      if (const std::string why = TextProblem(item.Scalar()); !why.empty()) {
        ctx_.Add(Child(key) + "[" + std::to_string(i) + "]", &item, why);
        return false;
      }
      v.push_back(n[i].Scalar());
    }
    return true;
  }
  // Exactly `count` finite numbers.
  bool Numbers(const char* key, std::vector<double>& v, std::size_t count) {
    std::vector<std::string> raw;
    if (!Scalars(key, raw)) return false;
    YAML::Node n = node_[key];
    if (raw.size() != count) {
      Bad(key, n, "expected " + std::to_string(count) + " numbers, got " + std::to_string(raw.size()));
      return false;
    }
    v.clear();
    for (std::size_t i = 0; i < count; ++i) {
      double x;
      const YAML::Node item = n[i];
      if (!DecodeDouble(item, x) || !std::isfinite(x)) {
        ctx_.Add(Child(key) + "[" + std::to_string(i) + "]", &item, "expected a finite number, got '" + raw[i] + "'");
        return false;
      }
      v.push_back(x);
    }
    return true;
  }
  bool Has(const char* key) const { return ok_ && node_.IsDefined() && node_.IsMap() && node_[key].IsDefined(); }
  const std::string& path() const { return path_; }
  Ctx& ctx() { return ctx_; }

  void Points(const char* key, std::vector<std::array<double, 2>>& v) {
    YAML::Node n;
    if (!Get(key, n)) return;
    if (!n.IsSequence()) {
      Bad(key, n, "expected a list of [x, y] points, got " + Show(n));
      return;
    }
    v.clear();
    for (std::size_t i = 0; i < n.size(); ++i) {
      std::array<double, 2> p{};
      const YAML::Node item = n[i];
      bool good = item.IsSequence() && item.size() == 2;
      for (std::size_t j = 0; good && j < 2; ++j)
        good = DecodeDouble(item[j], p[j]) &&
               std::isfinite(p[j]);
      if (!good) {
        ctx_.Add(Child(key) + "[" + std::to_string(i) + "]", &item,
                 "expected a point [x, y] of two finite numbers, got " + Show(item));
        continue;
      }
      v.push_back(p);
    }
  }
  // Unknown keys are errors (a typo must not silently fall back to a default).
  void Finish() {
    if (!ok_ || !node_.IsDefined() || !node_.IsMap()) return;
    for (auto it = node_.begin(); it != node_.end(); ++it) {
      const std::string k = it->first.Scalar();
      if (seen_.count(k)) continue;
      std::string valid;
      for (const auto& s : seen_) valid += (valid.empty() ? "" : ", ") + s;
      ctx_.Add(Child(k), &it->first, "unknown key" + (valid.empty() ? std::string() : " (valid here: " + valid + ")"));
    }
  }

 private:
  std::string Child(const std::string& key) const { return path_.empty() ? key : path_ + "." + key; }
  bool Get(const char* key, YAML::Node& out) {
    seen_.insert(key);
    if (!ok_ || !node_.IsDefined() || node_.IsNull()) return false;
    const YAML::Node n = node_[key];
    if (!n.IsDefined()) return false;
    if (n.Mark().line >= 0) ctx_.lines[Child(key)] = n.Mark().line + 1;
    out.reset(n);
    return true;
  }
  void Bad(const char* key, const YAML::Node& n, const std::string& msg) { ctx_.Add(Child(key), &n, msg); }
  // A fraction keeps `fallback`; other number forms (0x1F, 010, 1e3, +5) get a message naming the rule.
  static std::string NotDecimal(const YAML::Node& n, const std::string& fallback) {
    double d;
    if (n.IsScalar() && !n.Scalar().empty() && std::string("+-0123456789").find(n.Scalar()[0]) != std::string::npos &&
        !(YAML::convert<double>::decode(n, d) && std::isfinite(d) && d != std::floor(d)))
      return "expected a decimal whole number, got " + Show(n);
    return fallback + Show(n);
  }
  static std::string Show(const YAML::Node& n) {
    if (n.IsScalar()) return "'" + n.Scalar() + "'";
    if (n.IsSequence()) return "a list";
    if (n.IsMap()) return "a mapping";
    return "nothing";
  }

  Ctx& ctx_;
  YAML::Node node_;
  std::string path_;
  bool ok_ = true;
  std::set<std::string> seen_;
};

// ---------------------------------------------------------------------------------------------
// writing

class Writer {
 public:
  explicit Writer(YAML::Emitter& out) : out_(out) {}
  void Num(const char* key, double& v, Range, const char* unit = "") {
    out_ << YAML::Key << key << YAML::Value << FormatDouble(v);
    if (*unit) out_ << YAML::Comment(unit);
  }
  void Int(const char* key, int& v, int, int) { out_ << YAML::Key << key << YAML::Value << v; }
  void Seed(const char* key, std::uint64_t& v) {
    out_ << YAML::Key << key << YAML::Value << std::to_string(v);
  }
  void Bool(const char* key, bool& v) { out_ << YAML::Key << key << YAML::Value << (v ? "true" : "false"); }
  void Str(const char* key, std::string& v) {
    out_ << YAML::Key << key << YAML::Value << YAML::DoubleQuoted << v;
  }
  template <class E>
  void Enum(const char* key, E& v, const Names<E>& names) {
    for (const auto& [name, value] : names)
      if (value == v) out_ << YAML::Key << key << YAML::Value << name;
  }
  template <class F>
  void Map(const char* key, F&& f) {
    out_ << YAML::Key << key << YAML::Value << YAML::BeginMap;
    f(*this);
    out_ << YAML::EndMap;
  }
  template <class T, class F>
  void List(const char* key, std::vector<T>& v, F&& f) {
    out_ << YAML::Key << key << YAML::Value;
    if (v.empty()) {
      out_ << YAML::Flow << YAML::BeginSeq << YAML::EndSeq;
      return;
    }
    out_ << YAML::BeginSeq;
    for (auto& item : v) {
      out_ << YAML::BeginMap;
      f(*this, item);
      out_ << YAML::EndMap;
    }
    out_ << YAML::EndSeq;
  }
  void Points(const char* key, std::vector<std::array<double, 2>>& v) {
    out_ << YAML::Key << key << YAML::Value << YAML::BeginSeq;
    for (auto& p : v)
      out_ << YAML::Flow << YAML::BeginSeq << FormatDouble(p[0]) << FormatDouble(p[1]) << YAML::EndSeq;
    out_ << YAML::EndSeq;
  }

 private:
  YAML::Emitter& out_;
};

// ---------------------------------------------------------------------------------------------
// the keys, once

template <class V>
void Visit(V& v, RobotParams& p) {
  v.Num("mass", p.mass, Positive(), "kg");
  v.Num("inertia", p.inertia, Positive(), "kg m^2, yaw, about the rear-axle midpoint");
  v.Num("wheel_radius", p.wheel_radius, Positive(), "m");
  v.Num("half_track", p.half_track, Positive(), "m, half the distance between driven wheels");
  v.Num("torque_limit", p.torque_limit, Positive(), "N m per wheel");
}

template <class V>
void Visit(V& v, ReferenceSpec& r) {
  v.Enum("type", r.kind, kRefKinds);
  switch (r.kind) {
    case RefKind::kLine:
      v.Num("x0", r.x0, Any(), "m");
      v.Num("y0", r.y0, Any(), "m");
      v.Num("vx", r.vx, Any(), "m/s");
      v.Num("vy", r.vy, Any(), "m/s");
      break;
    case RefKind::kSine:
      v.Num("x0", r.x0, Any(), "m");
      v.Num("y0", r.y0, Any(), "m");
      v.Num("vx", r.vx, Positive(), "m/s");
      v.Num("amplitude", r.amplitude, Any(), "m");
      v.Num("omega", r.omega, Any(), "rad/s");
      break;
    case RefKind::kCircle:
      v.Num("cx", r.cx, Any(), "m");
      v.Num("cy", r.cy, Any(), "m");
      v.Num("radius", r.radius, Positive(), "m");
      v.Num("omega", r.omega, Any(), "rad/s, positive = counter-clockwise");
      v.Num("phase", r.phase, Any(), "rad, start angle on the circle");
      break;
    case RefKind::kLemniscate:
      v.Num("cx", r.cx, Any(), "m");
      v.Num("cy", r.cy, Any(), "m");
      v.Num("radius", r.radius, Positive(), "m, half-width a: x = a sin(wt), y = a/2 sin(2wt)");
      v.Num("omega", r.omega, Any(), "rad/s");
      v.Num("phase", r.phase, Any(), "rad");
      break;
    case RefKind::kWaypoints:
      v.Points("points", r.points);
      v.Num("speed", r.speed, Positive(), "m/s along the chord-length parameter");
      break;
  }
}

template <class V>
void Visit(V& v, InitialSpec& s) {
  v.Num("x", s.x, Any(), "m");
  v.Num("y", s.y, Any(), "m");
  v.Num("theta", s.theta, Any(), "rad");
  v.Num("v", s.v, Any(), "m/s forward speed");
  v.Num("omega", s.omega, Any(), "rad/s");
}

template <class V>
void Visit(V& v, TimeSpec& t) {
  v.Num("duration", t.duration, Positive(), "s");
  v.Num("physics_step", t.physics_step, Positive(), "s");
  v.Num("control_period", t.control_period, Positive(), "s, a multiple of physics_step");
  v.Num("log_period", t.log_period, Positive(), "s, a multiple of physics_step");
}

template <class V>
void Visit(V& v, PlantSpec& p) {
  v.Str("type", p.type);
  v.Enum("constraint", p.constraint, kConstraints);
  v.Str("model", p.model);
  static const Names<PlantSpec::DisturbancePoint> points = {{"reference", PlantSpec::DisturbancePoint::kReference},
                                                            {"com", PlantSpec::DisturbancePoint::kCom}};
  v.Enum("disturbance_point", p.disturbance_point, points);
}

template <class V>
void Visit(V& v, UncertaintySpec& u) {
  v.Num("mass_scale", u.mass_scale, Positive(), "plant mass / nominal");
  v.Num("inertia_scale", u.inertia_scale, Positive(), "plant yaw inertia / nominal");
}

template <class V>
void Visit(V& v, SineTerm& s) {
  v.Num("amplitude", s.amplitude, Any(), "m/s^2 or rad/s^2");
  v.Num("omega", s.omega, Any(), "rad/s");
  v.Num("phase", s.phase, Any(), "rad");
  v.Enum("function", s.cosine, kFunctions);
}

template <class V>
void Visit(V& v, DisturbanceWindow& w) {
  v.Enum("axis", w.axis, kAxes);
  v.Num("start", w.start, NonNegative(), "s");
  v.Num("end", w.end, PositiveOrInf(), "s, exclusive; .inf = until the end");
  v.Enum("type", w.kind, kDistKinds);
  switch (w.kind) {
    case DisturbanceKind::kConstant:
      v.Num("value", w.value, Any(), "m/s^2 or rad/s^2");
      break;
    case DisturbanceKind::kSines:
      v.List("terms", w.terms, [](auto& vv, SineTerm& s) { Visit(vv, s); });
      break;
    case DisturbanceKind::kRandomSines:
      v.Seed("seed", w.seed);
      v.Int("count", w.count, 1, 1000);
      v.Num("amplitude", w.amplitude, NonNegative(), "m/s^2 or rad/s^2, per term at most");
      v.Num("omega_min", w.omega_min, NonNegative(), "rad/s");
      v.Num("omega_max", w.omega_max, NonNegative(), "rad/s");
      break;
  }
}

template <class V>
void Visit(V& v, Switching& s) {
  v.Enum("type", s.kind, kSwitchKinds);
  v.Num("boundary", s.boundary, Positive(), "boundary-layer width of tanh(s/boundary)");
}

template <class V>
void Visit(V& v, SecondLayerParams& p) {
  v.Num("eta1", p.eta1, Positive());
  v.Num("eta2", p.eta2, Positive());
  v.Bool("heading_aligned", p.heading_aligned);
  v.Num("k1_s1", p.k1, Positive(), "1/s");
  v.Num("k2_s1", p.k2, NonNegative(), "m/s^2");
  v.Num("min_denominator", p.min_denominator, OpenUnit(), "fraction of |eta|/(r m)");
}

template <class V>
void Visit(V& v, HsmcParams& p) {
  v.Num("c1", p.c1, Positive(), "1/s");
  v.Num("c4", p.c4, Positive(), "1/s");
  v.Num("kx", p.kx, NonNegative(), "m/s^2");
  v.Num("ky", p.ky, NonNegative(), "m/s^2");
  v.Map("second_layer", [&](auto& s) { Visit(s, p.layer); });
  v.Num("c7", p.c7, Positive(), "1/s");
  v.Num("k1_s2", p.k1_s2, Positive(), "1/s");
  v.Num("k_theta", p.k_theta, NonNegative(), "rad/s^2");
  v.Map("switching", [&](auto& s) { Visit(s, p.sw); });
  v.Bool("use_observer", p.use_observer);
}

const Names<JacobianEstimate> kJacobians = {{"difference", JacobianEstimate::kDifference},
                                            {"model", JacobianEstimate::kModel}};

template <class V>
void Visit(V& v, AdaptationParams& p) {
  v.Bool("enabled", p.enabled);
  v.Num("rate", p.rate, NonNegative(), "learning rate omega");
  v.Num("bound_ratio", p.bound_ratio, AtLeastOne(), "gains stay in [g0/ratio, g0*ratio]");
  v.Enum("jacobian", p.jacobian, kJacobians);
}

template <class V>
void Visit(V& v, AhftsmcParams& p) {
  v.Num("c1", p.c1, Positive(), "1/s, initial value c1,0");
  v.Num("c2", p.c2, Positive());
  v.Num("c3", p.c3, Positive());
  v.Num("c4", p.c4, Positive(), "1/s");
  v.Num("c5", p.c5, Positive());
  v.Num("c6", p.c6, Positive());
  v.Num("alpha_x", p.alpha_x, AtLeastOne());
  v.Num("beta_x", p.beta_x, OpenUnit());
  v.Num("alpha_y", p.alpha_y, AtLeastOne());
  v.Num("beta_y", p.beta_y, OpenUnit());
  v.Num("kx", p.kx, Positive(), "m/s^2");
  v.Num("ky", p.ky, Positive(), "m/s^2");
  v.Map("second_layer", [&](auto& s) { Visit(s, p.layer); });
  v.Num("c7", p.c7, Positive(), "1/s");
  v.Num("c8", p.c8, Positive());
  v.Num("c9", p.c9, Positive());
  v.Num("alpha_theta", p.alpha_theta, AtLeastOne());
  v.Num("beta_theta", p.beta_theta, OpenUnit());
  v.Num("k1_s2", p.k1_s2, Positive(), "1/s");
  v.Num("k_theta", p.k_theta, Positive(), "rad/s^2");
  v.Num("phi", p.phi, NonNegative(), "singularity patch half-width; 0 = off");
  v.Map("switching", [&](auto& s) { Visit(s, p.sw); });
  v.Bool("use_observer", p.use_observer);
  v.Map("adaptation", [&](auto& s) { Visit(s, p.adaptation); });
}

template <class V>
void Visit(V& v, HfsmacParams& p) {
  v.Num("lp_x", p.lp_x, Positive(), "1/s");
  v.Num("li_x", p.li_x, NonNegative(), "1/s^2");
  v.Num("lp_y", p.lp_y, Positive(), "1/s");
  v.Num("li_y", p.li_y, NonNegative(), "1/s^2");
  v.Map("second_layer", [&](auto& s) { Visit(s, p.layer); });
  v.Num("phi_s1", p.phi_s1, Positive(), "fuzzy input scale of s1");
  v.Num("lp_t", p.lp_t, Positive(), "1/s");
  v.Num("li_t", p.li_t, NonNegative(), "1/s^2");
  v.Num("k1_s2", p.k1_s2, Positive(), "1/s");
  v.Num("k2_s2", p.k2_s2, NonNegative(), "rad/s^2");
  v.Num("phi_s2", p.phi_s2, Positive());
  v.Int("harmonics", p.harmonics, 0, 100);
  v.Num("base_omega", p.base_omega, Positive(), "rad/s");
  v.Num("gamma", p.gamma, NonNegative());
  v.Num("leak", p.leak, NonNegative());
  v.Num("estimate_max", p.estimate_max, Positive(), "m/s^2, bound of |fhat_x|, |fhat_y| (weight projection)");
  v.Num("estimate_max_theta", p.estimate_max_theta, Positive(), "rad/s^2, bound of |fhat_theta|");
  v.Bool("freeze_when_saturated", p.freeze_when_saturated);
  v.Bool("use_observer", p.use_observer);
  v.Num("integral_limit", p.integral_limit, Positive());
}

template <class V>
void Visit(V& v, AbhsmcParams& p) {
  v.Num("c1", p.c1, Positive(), "1/s");
  v.Num("c4", p.c4, Positive(), "1/s");
  v.Map("second_layer", [&](auto& s) { Visit(s, p.layer); });
  v.Num("cb1", p.cb1, Positive(), "1/s");
  v.Num("cb2", p.cb2, Positive(), "1/s");
  v.Num("ks", p.ks, NonNegative(), "rad/s^2");
  v.Map("switching", [&](auto& s) { Visit(s, p.sw); });
  v.Int("grid", p.grid, 1, 8);
  v.Num("e_scale", p.e_scale, Positive(), "m");
  v.Num("v_scale", p.v_scale, Positive(), "m/s");
  v.Num("theta_scale", p.theta_scale, Positive(), "rad");
  v.Num("omega_scale", p.omega_scale, Positive(), "rad/s");
  v.Num("width", p.width, Positive());
  v.Num("gamma", p.gamma, NonNegative());
  v.Num("gamma_b", p.gamma_b, NonNegative());
  v.Num("leak", p.leak, NonNegative());
  v.Num("w_max", p.w_max, Positive());
  v.Num("b_min", p.b_min, Positive());
  v.Num("b_max", p.b_max, Positive());
  v.Bool("use_observer", p.use_observer);
}

template <class V>
void Visit(V& v, FtdoParams& p) {
  v.Num("xi1", p.xi1, Positive());
  v.Num("xi2", p.xi2, Positive());
  v.Num("xi3", p.xi3, Positive());
  v.Num("lq", p.lq, Positive(), "bound on |d''|");
  v.Enum("discretization", p.discretization, kDiscretizations);
  v.Int("substeps", p.substeps, 1, 1000);
}

template <class V>
void Visit(V& v, Scenario& s) {
  v.Str("name", s.name);
  v.Str("description", s.description);
  v.Map("robot", [&](auto& r) { Visit(r, s.robot); });
  v.Map("reference", [&](auto& r) { Visit(r, s.reference); });
  v.Map("initial", [&](auto& r) { Visit(r, s.initial); });
  v.Map("time", [&](auto& r) { Visit(r, s.time); });
  v.Map("plant", [&](auto& r) { Visit(r, s.plant); });
  v.Map("uncertainty", [&](auto& r) { Visit(r, s.uncertainty); });
  v.List("disturbances", s.disturbances, [](auto& r, DisturbanceWindow& w) { Visit(r, w); });
  v.Map("guidance", [&](auto& r) {
    r.Num("lateral_gain", s.guidance.lateral_gain, NonNegative(), "1/m, 0 = off (the paper)");
  });
  v.Str("controller", s.controller);
  v.Map("controllers", [&](auto& c) {
    c.Map("hsmc", [&](auto& r) { Visit(r, s.controllers.hsmc); });
    c.Map("ahftsmc", [&](auto& r) { Visit(r, s.controllers.ahftsmc); });
    c.Map("hfsmac", [&](auto& r) { Visit(r, s.controllers.hfsmac); });
    c.Map("abhsmc", [&](auto& r) { Visit(r, s.controllers.abhsmc); });
  });
  v.Map("observer", [&](auto& r) { Visit(r, s.observer); });
  v.Map("metrics", [&](auto& m) {
    m.Map("settling_band", [&](auto& b) {
      b.Num("x", s.metrics.band[0], Positive(), "m");
      b.Num("y", s.metrics.band[1], Positive(), "m");
      b.Num("theta", s.metrics.band[2], Positive(), "rad");
    });
    m.Num("window_start", s.metrics.window_start, NonNegative(), "s, 0 = no window; none if the run ends first");
  });
  v.Map("video", [&](auto& r) {
    r.Int("width", s.video.width, 16, 7680);
    r.Int("height", s.video.height, 16, 4320);
    r.Num("fps", s.video.fps, Fps(), "frames per simulated second");
    r.Str("camera", s.video.camera);
    r.Bool("shadows", s.video.shadows);
    r.Bool("reflections", s.video.reflections);
    r.Int("multisample", s.video.multisample, 0, 16);
    r.Bool("ghost", s.video.ghost);
    r.Bool("trail", s.video.trail);
    r.Bool("path", s.video.path);
    r.Int("crf", s.video.crf, 0, 51);
  });
  v.Map("limits", [&](auto& r) {
    r.Num("max_position_error", s.limits.max_position_error, Positive(), "m");
    r.Num("max_speed", s.limits.max_speed, Positive(), "m/s and rad/s");
  });
}

// ---------------------------------------------------------------------------------------------
// cross-field checks

void CrossCheck(const Scenario& s, Ctx& ctx) {
  auto add = [&](const std::string& key, const std::string& msg) {
    ctx.Add(key, nullptr, msg);
  };
  const TimeSpec& t = s.time;
  // counts the runner allocates and loops over, bounded before any whole-multiple check (whose
  // StepRatio is 0 beyond 2^52 and would give a misleading message)
  bool counts_ok = true;
  auto count = [&](const char* key, double num, double den, const char* what, double limit) {
    if (!(num > 0) || !(den > 0)) return;
    const double n = num / den;
    if (n > limit) {
      add(key, std::string("gives ") + FormatCount(n) + " " + what + ", more than the limit " + FormatCount(limit));
      counts_ok = false;
    }
  };
  count("time.duration", t.duration, t.physics_step, "physics steps (time.duration / time.physics_step)", kMaxPhysicsSteps);
  count("time.duration", t.duration, t.log_period, "log rows (time.duration / time.log_period)", kMaxLogRows);
  count("time.control_period", t.control_period, t.physics_step,
        "physics steps (time.control_period / time.physics_step)", kMaxPhysicsSteps);
  count("time.log_period", t.log_period, t.physics_step, "physics steps (time.log_period / time.physics_step)",
        kMaxPhysicsSteps);
  if (counts_ok && t.physics_step > 0 && t.control_period > 0 && StepRatio(t.control_period, t.physics_step) == 0)
    add("time.control_period", "must be a whole multiple of time.physics_step (" +
                                   FormatDouble(t.physics_step) + "), got " + FormatDouble(t.control_period));
  if (counts_ok && t.physics_step > 0 && t.log_period > 0 && StepRatio(t.log_period, t.physics_step) == 0)
    add("time.log_period", "must be a whole multiple of time.physics_step (" +
                               FormatDouble(t.physics_step) + "), got " + FormatDouble(t.log_period));
  if (counts_ok && t.physics_step > 0 && t.duration > 0 && StepRatio(t.duration, t.physics_step) == 0)
    add("time.duration", "must be a whole multiple of time.physics_step (" +
                             FormatDouble(t.physics_step) + "), got " + FormatDouble(t.duration));

  for (std::size_t i = 0; i < s.disturbances.size(); ++i) {
    const auto& w = s.disturbances[i];
    const std::string p = "disturbances[" + std::to_string(i) + "]";
    if (!(w.end > w.start))
      add(p + ".end", "must be after start (" + FormatDouble(w.start) + "), got " + FormatDouble(w.end));
    if (w.kind == DisturbanceKind::kRandomSines && w.omega_max < w.omega_min)
      add(p + ".omega_max", "must be >= omega_min (" + FormatDouble(w.omega_min) + ")");
  }

  const ReferenceSpec& r = s.reference;
  if (r.kind == RefKind::kWaypoints) {
    if (r.points.size() < 2) {
      add("reference.points", "needs at least two points");
    } else {
      double len = 0;
      for (std::size_t i = 1; i < r.points.size(); ++i) {
        const double l = std::hypot(r.points[i][0] - r.points[i - 1][0], r.points[i][1] - r.points[i - 1][1]);
        if (!(l > 0)) add("reference.points", "points " + std::to_string(i - 1) + " and " + std::to_string(i) + " coincide");
        len += l;
      }
      if (r.speed > 0 && len / r.speed < t.duration)
        add("time.duration", "the waypoint path ends at t = " + FormatDouble(len / r.speed) +
                                 " s (length " + FormatDouble(len) + " m at reference.speed), before the run ends");
    }
  }

  const auto names = ControllerNames();
  if (std::find(names.begin(), names.end(), s.controller) == names.end()) {
    std::string valid;
    for (const auto& n : names) valid += (valid.empty() ? "" : ", ") + n;
    add("controller", "unknown controller '" + s.controller + "' (valid: " + valid + ")");
  }
  if (s.video.width % 2 || s.video.height % 2)
    add(s.video.width % 2 ? "video.width" : "video.height", "must be even (H.264 yuv420p)");
  if (s.video.camera != "follow" && s.video.camera != "overview")
    add("video.camera", "expected one of follow, overview, got '" + s.video.camera + "'");
  if (s.controllers.abhsmc.b_max < s.controllers.abhsmc.b_min)
    add("controllers.abhsmc.b_max", "must be >= b_min");
  if (s.plant.type != "analytic" && s.plant.type != "mujoco")
    add("plant.type", "unknown plant '" + s.plant.type + "' (valid: analytic, mujoco)");
  if (s.plant.type == "mujoco" && !s.plant.model.empty()) {
    struct stat st;
    if (::stat(s.plant.model.c_str(), &st) != 0 || (S_ISREG(st.st_mode) && ::access(s.plant.model.c_str(), R_OK) != 0))
      add("plant.model", "cannot read the model file '" + s.plant.model + "': " + std::strerror(errno));
    else if (!S_ISREG(st.st_mode))
      add("plant.model", "the model file '" + s.plant.model + "' is not a regular file");
  }
  if (ValidUtf8(s.name))  // else Str has said so
    if (const std::string why = NameProblem(s.name); !why.empty()) add("name", why);
  // the model itself, once everything it depends on is valid
  if (s.plant.type == "mujoco" && ctx.problems.empty() && g_model_check)
    for (const auto& [key, msg] : g_model_check(s)) add(key, msg);
}

// ---------------------------------------------------------------------------------------------
// overrides

void ApplyOverride(YAML::Node& root, const std::string& spec, Ctx& ctx) {
  const std::string origin = "--set " + spec;
  const auto eq = spec.find('=');
  if (eq == std::string::npos || eq == 0) {
    ctx.Add(Problem{origin, 0, "", "expected KEY=VALUE (e.g. time.duration=5)"});
    return;
  }
  const std::string key = spec.substr(0, eq), text = spec.substr(eq + 1);
  auto bad = [&](const std::string& k, const std::string& msg) { ctx.Add(Problem{origin, 0, k, msg}); };
  if (!ValidUtf8(spec)) return bad(key, "not valid UTF-8");
  std::vector<std::string> parts;  // by hand: getline would drop a trailing empty segment
  for (std::size_t b = 0;;) {
    const std::size_t dot = key.find('.', b);
    parts.push_back(key.substr(b, dot == std::string::npos ? std::string::npos : dot - b));
    if (dot == std::string::npos) break;
    b = dot + 1;
  }
  for (const auto& part : parts)
    if (part.empty()) return bad(key, "empty key segment");
  YAML::Node value;
  try {
    value = LoadBounded(text);
  } catch (const YAML::Exception& e) {
    return bad(key, "value is not valid YAML: " + e.msg);
  } catch (const TooManyNodes& e) {
    return bad(key, e.Message());
  }
  bool value_ok = true;
  const bool bounded = WalkTree(value, key, [&](const std::string& path, const YAML::Mark&, const std::string& msg) {
    bad(path, msg);
    value_ok = false;
  });
  if (!bounded) return bad(key, TooManyNodes{0, true}.Message());
  if (!value_ok) return;

  YAML::Node cur = root;
  std::string path, created;  // created: the first mapping key this override adds
  for (std::size_t i = 0; i < parts.size(); ++i) {
    const std::string& part = parts[i];
    const bool last = i + 1 == parts.size();
    const bool index = part.find_first_not_of("0123456789") == std::string::npos;
    if (index && cur.IsSequence()) {
      std::size_t k = 0;
      const auto res = std::from_chars(part.data(), part.data() + part.size(), k);
      path += "[" + part + "]";
      if (res.ec != std::errc() || k >= cur.size())
        return bad(key, "list index out of range (the list has " + std::to_string(cur.size()) + " items)");
      if (last) {
        cur[k] = value;
      } else {
        YAML::Node next = cur[k];
        cur.reset(next);
      }
      continue;
    }
    path += (path.empty() ? "" : ".") + part;
    if (cur.IsDefined() && !cur.IsNull() && !cur.IsMap())
      return bad(key, "'" + path + "' is inside a value that is not a mapping");
    if (created.empty() && !cur[part].IsDefined()) created = path;
    if (last) {
      cur[part] = value;
    } else {
      YAML::Node next = cur[part];
      if (!next.IsDefined() || next.IsNull()) {
        cur[part] = YAML::Node(YAML::NodeType::Map);
        next.reset(cur[part]);
      }
      cur.reset(next);
    }
  }
  ctx.overrides[path] = spec;
  // an unknown key this override made up (bogus in bogus.key=1) is its problem, not the file's
  if (!created.empty()) ctx.created.emplace(created, spec);
}

// The first document of `text`, bounded (kMaxYamlNodes) and with duplicate keys reported.
// Throws ConfigError when the document cannot be read at all.
YAML::Node LoadDocument(const std::string& text, Ctx& ctx) {
  if (text.size() > kMaxConfigBytes)
    throw ConfigError({Problem{ctx.file, 0, "", "the file is larger than " + std::to_string(kMaxConfigBytes >> 20) + " MB"}});
  YAML::Node root;
  try {
    root = LoadBounded(text);
  } catch (const YAML::ParserException& e) {
    throw ConfigError({Problem{ctx.file, e.mark.line + 1, "", "malformed YAML: " + e.msg}});
  } catch (const TooManyNodes& e) {
    throw ConfigError({Problem{ctx.file, e.line, "", e.Message()}});
  }
  const bool bounded = WalkTree(root, "", [&](const std::string& path, const YAML::Mark& m, const std::string& msg) {
    ctx.Add(Problem{ctx.file, m.line + 1, path, msg});
  });
  // an alias inside its own anchor makes a cycle the counter cannot see
  if (!bounded) throw ConfigError({Problem{ctx.file, 0, "", TooManyNodes{0, true}.Message()}});
  return root;
}

// A regular file of at most `limit` bytes at `path`; empty, or what is wrong.
std::string RegularFileProblem(const std::string& path, std::size_t limit) {
  struct stat st;
  if (::stat(path.c_str(), &st) != 0) return std::string("cannot open the file for reading: ") + std::strerror(errno);
  if (!S_ISREG(st.st_mode))
    return std::string("not a regular file (") +
           (S_ISDIR(st.st_mode) ? "a directory" : S_ISFIFO(st.st_mode) ? "a FIFO"
                                : S_ISCHR(st.st_mode) || S_ISBLK(st.st_mode) ? "a device" : "a socket or other") + ")";
  if (static_cast<std::uintmax_t>(st.st_size) > limit)
    return "the file is larger than " + std::to_string(limit >> 20) + " MB";
  return {};
}

// Whether `path` was set (or replaced with its section) by an override.
bool FromOverride(const Ctx& ctx, const std::string& path) {
  for (const auto* origins : {&ctx.overrides, &ctx.created})
    for (const auto& kv : *origins)
      if (path == kv.first || path.rfind(kv.first + ".", 0) == 0) return true;
  return false;
}

// Absolute and lexically normal, relative paths taken against `dir` (empty: the current one),
// so a resolved scenario names the same file from any directory.
std::string AbsolutePath(const std::string& path, const std::string& dir) {
  namespace fs = std::filesystem;
  fs::path p(path);
  if (p.is_relative() && !dir.empty()) p = fs::path(dir) / p;
  std::error_code ec;
  const fs::path abs = fs::absolute(p, ec);
  return ec ? path : abs.lexically_normal().string();
}

std::string Folder(const std::string& file) { return std::filesystem::path(file).parent_path().string(); }

}  // namespace

std::string ReadConfigFile(const std::string& path) {
  auto fail = [&](const std::string& msg) { throw ConfigError({Problem{path, 0, "", msg}}); };
  // stat first: opening a FIFO blocks, reading a directory gives nothing, /dev/zero never ends
  if (std::string why = RegularFileProblem(path, kMaxConfigBytes); !why.empty()) fail(why);
  const int fd = ::open(path.c_str(), O_RDONLY | O_CLOEXEC | O_NONBLOCK);
  if (fd < 0) fail(std::string("cannot open the file for reading: ") + std::strerror(errno));
  struct stat st;
  if (::fstat(fd, &st) != 0 || !S_ISREG(st.st_mode)) {  // replaced since the stat
    ::close(fd);
    fail("not a regular file");
  }
  std::string text;
  char buf[1 << 16];
  for (;;) {
    const ssize_t n = ::read(fd, buf, sizeof buf);
    if (n < 0 && errno == EINTR) continue;
    if (n < 0) {
      const int err = errno;
      ::close(fd);
      fail(std::string("read error: ") + std::strerror(err));
    }
    if (n == 0) break;
    text.append(buf, static_cast<std::size_t>(n));
    if (text.size() > kMaxConfigBytes) {  // grew since the stat
      ::close(fd);
      fail("the file is larger than " + std::to_string(kMaxConfigBytes >> 20) + " MB");
    }
  }
  ::close(fd);
  return text;
}

// ---------------------------------------------------------------------------------------------
// sweep files

SweepSpec LoadSweepFile(const std::string& path) {
  const std::string text = ReadConfigFile(path);
  Ctx ctx;
  ctx.file = path;
  YAML::Node root = LoadDocument(text, ctx);
  SweepSpec sw;
  sw.file = path;
  Reader r(ctx, root, "");
  r.Str("name", sw.name);
  r.Str("base", sw.base);
  r.Scalars("controllers", sw.controllers);
  r.Scalars("plants", sw.plants);
  r.Int("draws", sw.draws, 1, 10000000);
  r.Seed("seed", sw.seed);
  r.Scalars("sets", sw.sets);
  r.List("vary", sw.vary, [](Reader& v, VaryItem& item) {
    if (v.Has("key") == v.Has("keys")) {
      v.ctx().Add(v.path(), nullptr, "give either key or keys");
    }
    std::string one;
    v.Str("key", one);
    if (!one.empty()) item.keys = {one};
    v.Scalars("keys", item.keys);
    const int kinds = v.Has("uniform") + v.Has("normal") + v.Has("choice");
    if (kinds != 1) v.ctx().Add(v.path(), nullptr, "give exactly one of uniform: [lo, hi], normal: [mean, std], choice: [...]");
    std::vector<double> ab;
    if (v.Numbers("uniform", ab, 2)) {
      item.kind = VaryItem::Kind::kUniform;
      item.a = ab[0];
      item.b = ab[1];
      if (ab[1] < ab[0]) v.ctx().Add(v.path() + ".uniform", nullptr, "upper bound below lower bound");
    }
    if (v.Numbers("normal", ab, 2)) {
      item.kind = VaryItem::Kind::kNormal;
      item.a = ab[0];
      item.b = ab[1];
      if (ab[1] < 0) v.ctx().Add(v.path() + ".normal", nullptr, "standard deviation must be >= 0");
    }
    if (v.Scalars("choice", item.choices)) {
      item.kind = VaryItem::Kind::kChoice;
      if (item.choices.empty()) v.ctx().Add(v.path() + ".choice", nullptr, "needs at least one value");
    }
    static const Names<VaryItem::Mode> modes = {{"absolute", VaryItem::Mode::kAbsolute},
                                                {"relative", VaryItem::Mode::kRelative},
                                                {"offset", VaryItem::Mode::kOffset}};
    v.Enum("mode", item.mode, modes);
    if (item.kind == VaryItem::Kind::kChoice && item.mode != VaryItem::Mode::kAbsolute)
      v.ctx().Add(v.path() + ".mode", nullptr, "choice values are absolute");
  });
  r.Finish();
  for (std::size_t i = 0; i < sw.vary.size(); ++i) sw.vary[i].line = ctx.LineOf("vary[" + std::to_string(i) + "]");
  if (sw.base.empty()) ctx.Add("base", nullptr, "the base scenario is required");
  if (ValidUtf8(sw.name))  // else Str has said so
    if (const std::string why = NameProblem(sw.name); !why.empty()) ctx.Add("name", nullptr, why);
  const auto names = ControllerNames();
  for (const auto& c : sw.controllers)
    if (std::find(names.begin(), names.end(), c) == names.end()) ctx.Add("controllers", nullptr, "unknown controller '" + c + "'");
  for (const auto& p : sw.plants)
    if (p != "analytic" && p != "mujoco") ctx.Add("plants", nullptr, "unknown plant '" + p + "' (valid: analytic, mujoco)");
  // the base is relative to the sweep file
  if (!sw.base.empty() && sw.base[0] != '/') {
    const auto slash = path.find_last_of('/');
    if (slash != std::string::npos) sw.base = path.substr(0, slash + 1) + sw.base;
  }
  if (!sw.base.empty())
    if (const std::string why = RegularFileProblem(sw.base, kMaxConfigBytes); !why.empty())
      ctx.Add("base", nullptr, "'" + sw.base + "': " + why);
  std::stable_sort(ctx.problems.begin(), ctx.problems.end(),
                   [](const Problem& a, const Problem& b) { return a.line < b.line; });
  if (!ctx.problems.empty()) throw ConfigError(ctx.problems);
  return sw;
}

// ---------------------------------------------------------------------------------------------

Scenario ParseScenario(const std::string& text, const std::string& file,
                       const std::vector<std::string>& overrides) {
  Ctx ctx;
  ctx.file = file;
  YAML::Node root = LoadDocument(text, ctx);
  if (!root.IsDefined() || root.IsNull()) root = YAML::Node(YAML::NodeType::Map);
  if (!root.IsMap()) throw ConfigError({Problem{file, root.Mark().line + 1, "", "expected a mapping of sections at the top level"}});
  for (const auto& o : overrides) ApplyOverride(root, o, ctx);
  // an override into a node the file shares through an alias shows up everywhere it is used
  if (!overrides.empty() && !WalkTree(root, "", nullptr))
    throw ConfigError({Problem{file, 0, "", TooManyNodes{0, true}.Message() + " once the overrides are applied"}});

  Scenario s;
  Reader reader(ctx, root, "");
  Visit(reader, s);
  reader.Finish();
  if (!s.plant.model.empty())
    s.plant.model = AbsolutePath(s.plant.model, FromOverride(ctx, "plant.model") ? "" : Folder(file));
  CrossCheck(s, ctx);
  std::stable_sort(ctx.problems.begin(), ctx.problems.end(), [](const Problem& a, const Problem& b) {
    return a.file != b.file ? a.file < b.file : a.line < b.line;
  });
  if (!ctx.problems.empty()) throw ConfigError(ctx.problems);
  return s;
}

Scenario LoadScenarioFile(const std::string& path, const std::vector<std::string>& overrides) {
  return ParseScenario(ReadConfigFile(path), path, overrides);
}

std::string EmitScenario(const Scenario& scenario) {
  Scenario s = scenario;  // the visitor takes non-const references
  YAML::Emitter out;
  out << YAML::BeginMap;
  Writer w(out);
  Visit(w, s);
  out << YAML::EndMap;
  return std::string("# Fully resolved scenario written by wmr; `wmr run` accepts it back.\n") +
         out.c_str() + "\n";
}

}  // namespace wmr
