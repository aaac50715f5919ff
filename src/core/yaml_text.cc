#include "yaml_text.h"

#include <yaml-cpp/eventhandler.h>

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cmath>
#include <cstring>
#include <limits>
#include <map>
#include <set>
#include <sstream>
#include <vector>

#include "numeric_text.h"
#include "params.h"
#include "scenario_yaml.h"

namespace wmr {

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
  // `wmr compare` writes these beside the scenarios' folders
  for (const char* file : {"table.md", "table.csv", "gap.md", "gap.csv", "gap-offset.md", "gap-offset.csv"})
    if (n == file) return "must not be '" + n + "': wmr compare writes a file of that name beside the scenarios' folders";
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

std::string Describe(const Range& r) {
  constexpr double kInf = std::numeric_limits<double>::infinity();
  std::string s;
  if (r.lo > -kInf) s += std::string(r.lo_open ? "> " : ">= ") + FormatDouble(r.lo);
  if (r.hi < kInf) s += (s.empty() ? "" : " and ") + std::string(r.hi_open ? "< " : "<= ") + FormatDouble(r.hi);
  return s;
}

// ---------------------------------------------------------------------------------------------
// the document, before anything reads it

namespace {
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
}  // namespace

std::string TooManyNodes::Message() const {
  return aliases ? "the document expands to more than " + std::to_string(kMaxYamlNodes) + " nodes (YAML aliases)"
                 : "the document has more than " + std::to_string(kMaxYamlNodes) + " nodes";
}

YAML::Node LoadBounded(const std::string& text) {
  {
    std::stringstream in(text);
    YAML::Parser parser(in);
    NodeCounter counter;
    parser.HandleNextDocument(counter);  // YAML::Load reads the first document only, too
  }
  return YAML::Load(text);
}

// An alias is walked once per reference, iteratively (no deep recursion); a lookup sees the
// first of two duplicate keys, iteration both.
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

std::string ReadConfigFile(const std::string& path) {
  try {
    return ReadRegularFile(path, {kMaxConfigBytes, false});
  } catch (const FileError& e) {
    throw ConfigError({Problem{path, 0, "", e.why()}});
  }
}

}  // namespace wmr
