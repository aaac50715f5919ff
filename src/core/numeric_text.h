// The number conventions every output shares: doubles written in the shortest form that
// parses back to the same bits (so CSV, JSON lines and resolved scenarios reproduce runs), and
// uniform draws that are the same on every standard library (<random>'s distributions are not).
#pragma once

#include <charconv>
#include <random>
#include <string>

namespace wmr {

inline std::string ShortestDouble(double v) {
  char buf[32];
  auto res = std::to_chars(buf, buf + sizeof buf, v);
  return std::string(buf, res.ptr);
}

// The same, appended in place (no temporary string per value: the CSV writer's inner loop).
inline void AppendShortestDouble(std::string& out, double v) {
  char buf[32];
  auto res = std::to_chars(buf, buf + sizeof buf, v);
  out.append(buf, res.ptr);
}

// printf's "%.Ng" (N = precision) as the C locale writes it, whatever the process's locale (a
// Python caller may have set a decimal comma with locale.setlocale).
inline std::string GeneralDouble(double v, int precision) {
  char buf[64];
  auto res = std::to_chars(buf, buf + sizeof buf, v, std::chars_format::general, precision);
  return std::string(buf, res.ptr);
}

// Uniform in [0, 1) from the top 53 bits.
inline double Uniform01(std::mt19937_64& g) { return static_cast<double>(g() >> 11) * 0x1.0p-53; }

}  // namespace wmr
