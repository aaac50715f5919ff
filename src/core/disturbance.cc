#include "disturbance.h"

#include <cmath>
#include <random>

#include "mathutil.h"
#include "numeric_text.h"

namespace wmr {

Disturbance::Disturbance(const std::vector<DisturbanceWindow>& windows) : windows_(windows) {
  for (auto& w : windows_) {
    if (w.type != DisturbanceKind::kRandomSines) continue;
    std::mt19937_64 gen(w.seed);
    w.terms.clear();
    for (int i = 0; i < w.count; ++i) {
      SineTerm term;
      term.amplitude = w.amplitude * Uniform01(gen);
      term.omega = w.omega_min + (w.omega_max - w.omega_min) * Uniform01(gen);
      term.phase = 2.0 * kPi * Uniform01(gen);
      w.terms.push_back(term);
    }
    w.type = DisturbanceKind::kSines;
  }
}

Vec3 Disturbance::At(double t) const {
  Vec3 d{0, 0, 0};
  for (const auto& w : windows_) {
    if (t < w.start || t >= w.end) continue;
    double v = 0;
    if (w.type == DisturbanceKind::kConstant) {
      v = w.value;
    } else {
      for (const auto& s : w.terms) {
        const double arg = s.omega * t + s.phase;
        v += s.amplitude * (s.function == Wave::kCos ? std::cos(arg) : std::sin(arg));
      }
    }
    d[static_cast<int>(w.axis)] += v;
  }
  return d;
}

}  // namespace wmr
