// Shared scalar helpers for the control laws: angle wrapping, signed powers, the
// singularity patch for fast-terminal surfaces, and switching functions.
#pragma once

#include <cmath>

#include "params.h"

namespace wmr {

constexpr double kPi = 3.14159265358979323846;

// Wraps an angle to (-pi, pi].
inline double WrapAngle(double a) {
  a = std::remainder(a, 2.0 * kPi);  // [-pi, pi]
  return a <= -kPi ? a + 2.0 * kPi : a;
}

inline double Sign(double x) { return (x > 0.0) - (x < 0.0); }

// sig^p(e) = |e|^p sign(e).
inline double SigPow(double e, double p) { return std::pow(std::abs(e), p) * Sign(e); }

// Terminal term sig^b(e) for 0 < b < 1 with the C1 patch of Zhao, Li and Gao (IJC 2009):
// for |e| < phi, sig^b(e) is replaced by t1 e + t2 sig^2(e) with
//   t1 = (2 - b) phi^(b-1),  t2 = (b - 1) phi^(b-2),
// which matches value and slope at |e| = phi and has bounded slope t1 at e = 0. Without it
// d/dt sig^b(e) = b |e|^(b-1) e' is unbounded as e -> 0 with e' != 0 (docs/paper-notes.md section 3).
// phi <= 0 switches the patch off (the raw term; its derivative is then capped, see below).
struct TerminalTerm {
  double value;  // patched sig^b(e)
  double slope;  // d value / d e (>= 0, bounded when phi > 0)
};

// The exponent and patch width of one terminal term, with the patch coefficients computed once
// (they depend on b and phi only; pow is the cost of these laws).
struct TerminalShape {
  double b = 0.7, phi = 0.0, t1 = 0.0, t2 = 0.0;
  TerminalShape() = default;
  TerminalShape(double b_, double phi_) : b(b_), phi(phi_) {
    if (phi > 0.0) {
      t1 = (2.0 - b) * std::pow(phi, b - 1.0);
      t2 = (b - 1.0) * std::pow(phi, b - 2.0);
    }
  }
};

inline TerminalTerm Terminal(double e, const TerminalShape& k) {
  const double a = std::abs(e);
  if (k.phi > 0.0 && a < k.phi) return {k.t1 * e + k.t2 * a * e, k.t1 + 2.0 * k.t2 * a};
  if (a == 0.0) return {0.0, 0.0};  // raw term: slope undefined at 0; 0 is the only finite choice
  const double q = std::pow(a, k.b - 1.0);  // |e|^(b-1)
  return {q * e, k.b * q};
}

inline TerminalTerm Terminal(double e, double b, double phi) { return Terminal(e, TerminalShape(b, phi)); }

// Power term sig^a(e) for a >= 1 (no singularity): value and slope a |e|^(a-1).
inline TerminalTerm Power(double e, double a) {
  if (a == 1.0) return {e, 1.0};
  const double q = std::pow(std::abs(e), a - 1.0);  // |e|^(a-1)
  return {q * e, a * q};
}

// Switching function of a sliding variable: sign(s), or tanh(s / boundary) as a boundary
// layer that trades exact sliding for no chattering.
enum class SwitchKind { kSign, kTanh };

struct Switching {
  SwitchKind type = SwitchKind::kTanh;
  double boundary = 0.05;  // [units of s] boundary-layer width for tanh
  template <class A>
  void Serialize(A& a) {
    static const Names<SwitchKind> kinds = {{"sign", SwitchKind::kSign}, {"tanh", SwitchKind::kTanh}};
    a.Enum(WMR_NVP(type), kinds);
    a.Num(WMR_NVP(boundary), Positive(), "", "boundary-layer width of tanh(s/boundary)");
  }
  double operator()(double s) const {
    return type == SwitchKind::kSign ? Sign(s) : std::tanh(s / boundary);
  }
};

inline double Clamp(double x, double lo, double hi) { return x < lo ? lo : (x > hi ? hi : x); }

}  // namespace wmr
