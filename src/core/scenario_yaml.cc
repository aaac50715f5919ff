// The only place that knows the scenario file format. One visitor per struct lists its keys
// once; the Reader parses and checks them, the Writer emits them, so the two cannot drift.
#include "scenario_yaml.h"

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cmath>
#include <fstream>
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

ConfigError::ConfigError(std::vector<Problem> problems)
    : std::runtime_error(JoinProblems(problems)), problems_(std::move(problems)) {}

long StepRatio(double period, double step) {
  if (!(period > 0) || !(step > 0)) return 0;
  const double r = period / step;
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
// reading

struct Ctx {
  std::string file;
  std::vector<Problem> problems;
  std::map<std::string, std::string> overrides;  // dotted path -> "KEY=VALUE"
  std::map<std::string, int> lines;              // dotted path -> 1-based line

  void Add(const std::string& path, const YAML::Node* node, const std::string& msg) {
    Problem p{file, 0, path, msg};
    // a problem at or under an overridden path is the override's
    for (const auto& [k, origin] : overrides) {
      if (path == k || path.rfind(k + ".", 0) == 0 || path.rfind(k + "[", 0) == 0) {
        p.file = "--set " + origin;
        Add(std::move(p));
        return;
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
    if (!n.IsScalar() || !YAML::convert<double>::decode(n, x)) {
      Bad(key, n, "expected a number, got " + Show(n));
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
    long long x;
    if (!n.IsScalar() || !YAML::convert<long long>::decode(n, x)) {
      Bad(key, n, "expected a whole number, got " + Show(n));
      return;
    }
    if (x < lo || x > hi) {
      Bad(key, n, "must be between " + std::to_string(lo) + " and " + std::to_string(hi) +
                      ", got " + n.Scalar());
      return;
    }
    v = static_cast<int>(x);
  }
  void Seed(const char* key, std::uint64_t& v) {
    YAML::Node n;
    if (!Get(key, n)) return;
    unsigned long long x;
    if (!n.IsScalar() || n.Scalar().find('-') != std::string::npos ||
        !YAML::convert<unsigned long long>::decode(n, x)) {
      Bad(key, n, "expected a non-negative whole number, got " + Show(n));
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
      if (!YAML::convert<double>::decode(item, x) || !std::isfinite(x)) {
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
        good = item[j].IsScalar() && YAML::convert<double>::decode(item[j], p[j]) &&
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
  v.Num("w_max", p.w_max, Positive());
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
    r.Num("fps", s.video.fps, Positive(), "frames per simulated second");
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
  if (t.physics_step > 0 && t.control_period > 0 && StepRatio(t.control_period, t.physics_step) == 0)
    add("time.control_period", "must be a whole multiple of time.physics_step (" +
                                   FormatDouble(t.physics_step) + "), got " + FormatDouble(t.control_period));
  if (t.physics_step > 0 && t.log_period > 0 && StepRatio(t.log_period, t.physics_step) == 0)
    add("time.log_period", "must be a whole multiple of time.physics_step (" +
                               FormatDouble(t.physics_step) + "), got " + FormatDouble(t.log_period));
  if (t.physics_step > 0 && t.duration > 0 && StepRatio(t.duration, t.physics_step) == 0)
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
    std::ifstream model(s.plant.model);
    if (!model) add("plant.model", "cannot read the model file '" + s.plant.model + "'");
  }
}

// ---------------------------------------------------------------------------------------------
// overrides

void ApplyOverride(YAML::Node& root, const std::string& spec, Ctx& ctx) {
  const auto eq = spec.find('=');
  if (eq == std::string::npos || eq == 0) {
    ctx.Add(Problem{"--set " + spec, 0, "", "expected KEY=VALUE (e.g. time.duration=5)"});
    return;
  }
  const std::string key = spec.substr(0, eq), text = spec.substr(eq + 1);
  YAML::Node value;
  try {
    value = YAML::Load(text);
  } catch (const YAML::Exception& e) {
    ctx.Add(Problem{"--set " + spec, 0, key, "value is not valid YAML: " + e.msg});
    return;
  }
  std::vector<std::string> parts;
  std::stringstream ss(key);
  for (std::string part; std::getline(ss, part, '.');) parts.push_back(part);
  YAML::Node cur = root;
  std::string path;
  for (std::size_t i = 0; i < parts.size(); ++i) {
    const std::string& part = parts[i];
    const bool last = i + 1 == parts.size();
    const bool index = !part.empty() && part.find_first_not_of("0123456789") == std::string::npos;
    if (part.empty()) {
      ctx.Add(Problem{"--set " + spec, 0, key, "empty key segment"});
      return;
    }
    if (index && cur.IsSequence()) {
      const std::size_t k = std::stoul(part);
      path += "[" + part + "]";
      if (k >= cur.size()) {
        ctx.Add(Problem{"--set " + spec, 0, key, "list has " + std::to_string(cur.size()) + " items"});
        return;
      }
      if (last) {
        cur[k] = value;
      } else {
        YAML::Node next = cur[k];
        cur.reset(next);
      }
      continue;
    }
    path += (path.empty() ? "" : ".") + part;
    if (cur.IsDefined() && !cur.IsNull() && !cur.IsMap()) {
      ctx.Add(Problem{"--set " + spec, 0, key, "'" + path + "' is inside a value that is not a mapping"});
      return;
    }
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
}

}  // namespace

// ---------------------------------------------------------------------------------------------
// sweep files

SweepSpec LoadSweepFile(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw ConfigError({Problem{path, 0, "", "cannot open the file for reading"}});
  std::stringstream buf;
  buf << in.rdbuf();
  Ctx ctx;
  ctx.file = path;
  YAML::Node root;
  try {
    root = YAML::Load(buf.str());
  } catch (const YAML::ParserException& e) {
    throw ConfigError({Problem{path, e.mark.line + 1, "", "malformed YAML: " + e.msg}});
  }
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
  const auto names = ControllerNames();
  for (const auto& c : sw.controllers)
    if (std::find(names.begin(), names.end(), c) == names.end()) ctx.Add("controllers", nullptr, "unknown controller '" + c + "'");
  for (const auto& p : sw.plants)
    if (p != "analytic" && p != "mujoco") ctx.Add("plants", nullptr, "unknown plant '" + p + "' (valid: analytic, mujoco)");
  if (!ctx.problems.empty()) throw ConfigError(ctx.problems);
  // the base is relative to the sweep file
  if (!sw.base.empty() && sw.base[0] != '/') {
    const auto slash = path.find_last_of('/');
    if (slash != std::string::npos) sw.base = path.substr(0, slash + 1) + sw.base;
  }
  return sw;
}

// ---------------------------------------------------------------------------------------------

Scenario ParseScenario(const std::string& text, const std::string& file,
                       const std::vector<std::string>& overrides) {
  Ctx ctx;
  ctx.file = file;
  YAML::Node root;
  try {
    root = YAML::Load(text);
  } catch (const YAML::ParserException& e) {
    throw ConfigError({Problem{file, e.mark.line + 1, "", "malformed YAML: " + e.msg}});
  }
  if (!root.IsDefined() || root.IsNull()) root = YAML::Node(YAML::NodeType::Map);
  if (!root.IsMap()) throw ConfigError({Problem{file, root.Mark().line + 1, "", "expected a mapping of sections at the top level"}});
  for (const auto& o : overrides) ApplyOverride(root, o, ctx);

  Scenario s;
  Reader reader(ctx, root, "");
  Visit(reader, s);
  reader.Finish();
  CrossCheck(s, ctx);
  std::stable_sort(ctx.problems.begin(), ctx.problems.end(), [](const Problem& a, const Problem& b) {
    return a.file != b.file ? a.file < b.file : a.line < b.line;
  });
  if (!ctx.problems.empty()) throw ConfigError(ctx.problems);
  return s;
}

Scenario LoadScenarioFile(const std::string& path, const std::vector<std::string>& overrides) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw ConfigError({Problem{path, 0, "", "cannot open the file for reading"}});
  std::stringstream buf;
  buf << in.rdbuf();
  if (in.bad()) throw ConfigError({Problem{path, 0, "", "read error"}});
  return ParseScenario(buf.str(), path, overrides);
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
