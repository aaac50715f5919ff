// The third archive of params.h: lists every key a Serialize visits, with its type, unit, note,
// accepted range and default, for `wmr list` and the tools that read it (tools/wmr_list.py).
#pragma once

#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "params.h"

namespace wmr {

struct KeyInfo {
  std::string key;   // dotted path below the described struct; list items as "name[]."
  std::string type;  // number, integer, bool, string, enum, seed, list, points
  std::string unit, note;
  std::string range;                 // as in validation messages: "> 0", ">= 1 and <= 8"
  std::string value;                 // the default, written as the scenario file writes it
  std::vector<std::string> choices;  // enum names
};

class Describer {
 public:
  Describer(std::vector<KeyInfo>& out, std::string prefix = "") : out_(out), prefix_(std::move(prefix)) {}

  void Num(const char* key, double& v, Range r, const char* unit = "", const char* note = "") {
    Add(key, "number", unit, note, Describe(r), FormatDouble(v));
  }
  void Int(const char* key, int& v, int lo, int hi, const char* unit = "", const char* note = "") {
    Add(key, "integer", unit, note, ">= " + std::to_string(lo) + " and <= " + std::to_string(hi), std::to_string(v));
  }
  void Seed(const char* key, std::uint64_t& v, const char* note = "") {
    Add(key, "seed", "", note, ">= 0", std::to_string(v));
  }
  void Bool(const char* key, bool& v, const char* note = "") { Add(key, "bool", "", note, "", v ? "true" : "false"); }
  void Str(const char* key, std::string& v, const char* note = "") { Add(key, "string", "", note, "", v); }
  template <class E>
  void Enum(const char* key, E& v, const Names<E>& names, const char* note = "") {
    KeyInfo& k = Add(key, "enum", "", note, "", "");
    for (const auto& [name, value] : names) {
      k.choices.push_back(name);
      if (value == v) k.value = name;
    }
  }
  template <class T>
  void Section(const char* key, T& obj) {
    Describer sub(out_, prefix_ + key + ".");
    obj.Serialize(sub);
  }
  template <class F>
  void Map(const char* key, F&& f) {
    Describer sub(out_, prefix_ + key + ".");
    f(sub);
  }
  // A list is described by the keys of a default item.
  template <class T, class F>
  void List(const char* key, std::vector<T>& v, F&& f) {
    Add(key, "list", "", "", "", v.empty() ? "[]" : "");
    T item{};
    Describer sub(out_, prefix_ + key + "[].");
    f(sub, item);
  }
  void Points(const char* key, std::vector<std::array<double, 2>>&, const char* note = "") {
    Add(key, "points", "m", note, "", "");
  }
  void Require(bool, const char*, const std::string&, const char* = "") {}

 private:
  KeyInfo& Add(const char* key, const char* type, const char* unit, const char* note, std::string range,
               std::string value) {
    out_.push_back({prefix_ + key, type, unit, note, std::move(range), std::move(value), {}});
    return out_.back();
  }
  std::vector<KeyInfo>& out_;
  std::string prefix_;
};

// Every key of `obj` (a copy: Serialize takes a non-const reference).
template <class T>
std::vector<KeyInfo> DescribeKeys(T obj) {
  std::vector<KeyInfo> keys;
  Describer d(keys);
  obj.Serialize(d);
  return keys;
}

}  // namespace wmr
