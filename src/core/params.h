// Self-describing parameters. A parameter struct lists its keys once, beside its fields, in a
// template member (the pattern of Drake's Serialize(Archive*)):
//
//   template <class A> void Serialize(A& a) {
//     a.Num(WMR_NVP(c1), Positive(), "1/s");               // key "c1", unit, range
//     a.Num(WMR_NVP(phi), NonNegative(), "m", "0 = off");  // an optional note
//     a.Section(WMR_NVP(second_layer));                    // a nested struct with its own Serialize
//     a.Bool(WMR_NVP(use_observer));
//   }
//
// Every archive walks that one list: the YAML reader (validation: type, range, unknown keys),
// the writer (the resolved scenario.yaml and `validate --print`, units as comments) and the
// describer (`wmr list`: keys, units, defaults, ranges). WMR_NVP makes the key the field's name.
//
// Archive calls (key first; unit and note are optional strings):
//   Num(key, double&, Range, unit, note)     Int(key, int&, lo, hi, unit, note)
//   Bool(key, bool&, note)                   Str(key, std::string&, note)
//   Enum(key, E&, const Names<E>&, note)     Seed(key, std::uint64_t&, note)
//   Section(key, T&)                         Map(key, [&](auto& sub) {...})
//   List(key, std::vector<T>&, [](auto& sub, T& item) {...})
//   Points(key, std::vector<std::array<double, 2>>&, note)
#pragma once

#include <limits>
#include <string>
#include <utility>
#include <vector>

#define WMR_NVP(field) #field, field

namespace wmr {

// A closed or open interval of accepted values; allow_inf admits +inf (YAML .inf).
struct Range {
  double lo = -std::numeric_limits<double>::infinity(), hi = std::numeric_limits<double>::infinity();
  bool lo_open = false, hi_open = false;
  bool allow_inf = false;
};
inline Range Any() { return {}; }
inline Range Positive() { return {0, std::numeric_limits<double>::infinity(), true, false}; }
inline Range NonNegative() { return {0, std::numeric_limits<double>::infinity(), false, false}; }
inline Range OpenUnit() { return {0, 1, true, true}; }
inline Range AtLeastOne() { return {1, std::numeric_limits<double>::infinity(), false, false}; }
inline Range PositiveOrInf() { return {0, std::numeric_limits<double>::infinity(), true, false, true}; }
inline Range Between(double lo, double hi) { return {lo, hi, false, false}; }
// Keys with no natural bound (positions, angles, rates, amplitudes): |value| <= kMaxMagnitude in
// the key's unit. Beyond it a double cannot hold the small changes a run adds to it (a heading
// of 1e308 rad never moves: neighbouring doubles there are 1e292 apart).
inline constexpr double kMaxMagnitude = 1e6;
inline Range Magnitude() { return Between(-kMaxMagnitude, kMaxMagnitude); }
inline Range Above(double lo, double hi) { return {lo, hi, true, false}; }

// "> 0", ">= 1 and < 2", "" for Any().
std::string Describe(const Range& r);
// Shortest text that reads back to the same double ("0.1", "2.0", "1e-06", ".inf").
std::string FormatDouble(double v);

// The names an enum takes in YAML, in the order they are listed.
template <class E>
using Names = std::vector<std::pair<const char*, E>>;

// A unit and an optional note, joined as the scenario file's comment: "1/s, initial value".
inline std::string UnitComment(const char* unit, const char* note) {
  std::string s = unit ? unit : "";
  if (note && *note) s += (s.empty() ? "" : ", ") + std::string(note);
  return s;
}

}  // namespace wmr
