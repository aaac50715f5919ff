// The archives of the scenario and sweep loaders (internal to them): the Reader parses and
// checks the keys a Serialize lists (params.h), the Writer emits them, so the two cannot drift.
#pragma once

#include <yaml-cpp/yaml.h>

#include <array>
#include <charconv>
#include <cmath>
#include <cstdint>
#include <limits>
#include <map>
#include <set>
#include <string>
#include <vector>

#include "params.h"
#include "scenario_yaml.h"
#include "yaml_text.h"

namespace wmr {

// Problems found so far and where keys are, for one file and its overrides.
struct Ctx {
  std::string file;
  std::vector<Problem> problems;
  std::map<std::string, std::string> overrides;  // dotted path -> "KEY=VALUE"
  std::map<std::string, std::string> created;    // mapping keys an override added -> "KEY=VALUE"
  std::map<std::string, int> lines;              // dotted path -> 1-based line
  std::map<std::string, std::string> overlaid;   // dotted path an overlay supplied -> its file

  // `also`: another key the problem depends on (a check across keys), whose override owns it too.
  void Add(const std::string& path, const YAML::Node* node, const std::string& msg, const std::string& also = "") {
    Problem p{file, 0, path, msg};
    // a problem at or under an overridden path, or at a key an override created, is the override's
    auto at = [](const std::string& q, const std::string& k) {
      return q == k || q.rfind(k + ".", 0) == 0 || q.rfind(k + "[", 0) == 0;
    };
    auto under = [&](const std::string& k) { return at(path, k) || (!also.empty() && at(also, k)); };
    for (const auto* origins : {&overrides, &created}) {
      for (const auto& [k, origin] : *origins) {
        if (under(k)) {
          p.file = "--set " + origin;
          Add(std::move(p));
          return;
        }
      }
    }
    // at or under a path an overlay supplied: the overlay's (whose nodes carry its lines)
    for (const auto& [k, origin] : overlaid)
      if (at(path, k)) p.file = origin;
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

  void Num(const char* key, double& v, Range r, const char* /*unit*/ = "", const char* /*note*/ = "") {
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
  void Int(const char* key, int& v, int lo, int hi, const char* /*unit*/ = "", const char* /*note*/ = "") {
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
  void Seed(const char* key, std::uint64_t& v, const char* /*note*/ = "") {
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
  void Bool(const char* key, bool& v, const char* /*note*/ = "") {
    YAML::Node n;
    if (!Get(key, n)) return;
    bool x;
    if (!n.IsScalar() || !YAML::convert<bool>::decode(n, x)) {
      Bad(key, n, "expected true or false, got " + Show(n));
      return;
    }
    v = x;
  }
  void Str(const char* key, std::string& v, const char* /*note*/ = "") {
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
  void Enum(const char* key, E& v, const Names<E>& names, const char* /*note*/ = "") {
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
  template <class T>
  void Section(const char* key, T& obj) {
    Map(key, [&](Reader& sub) { obj.Serialize(sub); });
  }
  // A check across keys already read here; `key` is where the problem is reported.
  // `depends_on`: the other key of the check, so an override of either is blamed.
  void Require(bool ok, const char* key, const std::string& msg, const char* depends_on = "") {
    if (ok_ && !ok) ctx_.Add(Child(key), nullptr, msg, *depends_on ? Child(depends_on) : "");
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

  void Points(const char* key, std::vector<std::array<double, 2>>& v, const char* /*note*/ = "") {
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
        good = DecodeDouble(item[j], p[j]) && std::abs(p[j]) <= kMaxMagnitude;
      if (!good) {
        ctx_.Add(Child(key) + "[" + std::to_string(i) + "]", &item,
                 "expected a point [x, y] of two numbers within +-" + FormatDouble(kMaxMagnitude) + ", got " + Show(item));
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
  void Num(const char* key, double& v, Range, const char* unit = "", const char* note = "") {
    out_ << YAML::Key << key << YAML::Value << FormatDouble(v);
    Comment(unit, note);
  }
  void Int(const char* key, int& v, int, int, const char* unit = "", const char* note = "") {
    out_ << YAML::Key << key << YAML::Value << v;
    Comment(unit, note);
  }
  void Seed(const char* key, std::uint64_t& v, const char* = "") {
    out_ << YAML::Key << key << YAML::Value << std::to_string(v);
  }
  void Bool(const char* key, bool& v, const char* = "") { out_ << YAML::Key << key << YAML::Value << (v ? "true" : "false"); }
  void Str(const char* key, std::string& v, const char* = "") {
    out_ << YAML::Key << key << YAML::Value << YAML::DoubleQuoted << v;
  }
  template <class E>
  void Enum(const char* key, E& v, const Names<E>& names, const char* = "") {
    for (const auto& [name, value] : names)
      if (value == v) out_ << YAML::Key << key << YAML::Value << name;
  }
  template <class T>
  void Section(const char* key, T& obj) {
    Map(key, [&](Writer& sub) { obj.Serialize(sub); });
  }
  void Require(bool, const char*, const std::string&, const char* = "") {}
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
  void Points(const char* key, std::vector<std::array<double, 2>>& v, const char* = "") {
    out_ << YAML::Key << key << YAML::Value << YAML::BeginSeq;
    for (auto& p : v)
      out_ << YAML::Flow << YAML::BeginSeq << FormatDouble(p[0]) << FormatDouble(p[1]) << YAML::EndSeq;
    out_ << YAML::EndSeq;
  }

 private:
  void Comment(const char* unit, const char* note) {
    const std::string c = UnitComment(unit, note);
    if (!c.empty()) out_ << YAML::Comment(c);
  }
  YAML::Emitter& out_;
};

// The first document of `text`, bounded (kMaxYamlNodes) and with duplicate keys reported.
// Throws ConfigError when the document cannot be read at all.
YAML::Node LoadDocument(const std::string& text, Ctx& ctx);

}  // namespace wmr
