#include "reference.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

#include "mathutil.h"

namespace wmr {

// Natural cubic spline through (s_i, y_i), y the coordinate c of the points: the second
// derivatives M_i with M_0 = M_{n-1} = 0 solve, for i = 1 .. n-2, with h_i = s_{i+1} - s_i,
//   h_{i-1} M_{i-1} + 2 (h_{i-1} + h_i) M_i + h_i M_{i+1} = 6 ((y_{i+1} - y_i)/h_i - (y_i - y_{i-1})/h_{i-1}).
// The system is tridiagonal and strictly diagonally dominant, so elimination needs no pivot
// (the Thomas algorithm): O(n) time and memory. The operations and their order are those of LU
// with partial pivoting on the dense matrix (which picks no pivot here), so the result is the
// dense solution's bit for bit (tests/reference_test.cc checks it).
std::vector<double> NaturalSplineMoments(const std::vector<double>& s, const std::vector<std::array<double, 2>>& pts,
                                         int c) {
  const std::size_t n = s.size();
  std::vector<double> m(n, 0.0);
  if (n < 3) return m;
  const std::size_t k = n - 2;  // unknowns M_1 .. M_{n-2}, row r for knot r + 1
  std::vector<double> u(k), y(k), super(k);  // U's diagonal, L^-1 rhs, the super-diagonal h_i
  for (std::size_t r = 0; r < k; ++r) {
    const std::size_t i = r + 1;
    const double h0 = s[i] - s[i - 1], h1 = s[i + 1] - s[i];
    const double rhs = 6.0 * ((pts[i + 1][c] - pts[i][c]) / h1 - (pts[i][c] - pts[i - 1][c]) / h0);
    u[r] = 2.0 * (h0 + h1);
    y[r] = rhs;
    super[r] = h1;
    if (r == 0) continue;
    const double l = h0 / u[r - 1];  // the multiplier of row r - 1
    u[r] -= l * super[r - 1];
    y[r] -= l * y[r - 1];
  }
  m[k] = y[k - 1] / u[k - 1];
  for (std::size_t r = k - 1; r-- > 0;) m[r + 1] = (y[r] - super[r] * m[r + 2]) / u[r];
  return m;
}

Reference::Reference(const ReferenceSpec& spec) : spec_(spec) {
  if (spec_.type != RefKind::kWaypoints) return;
  const auto& pts = spec_.points;
  const int n = static_cast<int>(pts.size());
  if (n < 2) throw std::invalid_argument("waypoints: need at least two points");
  s_.assign(n, 0.0);
  for (int i = 1; i < n; ++i) {
    const double len = std::hypot(pts[i][0] - pts[i - 1][0], pts[i][1] - pts[i - 1][1]);
    if (!(len > 0)) throw std::invalid_argument("waypoints: consecutive points coincide");
    s_[i] = s_[i - 1] + len;
  }
  for (int c = 0; c < 2; ++c) m_[c] = NaturalSplineMoments(s_, pts, c);
}

double Reference::EndTime() const {
  if (spec_.type != RefKind::kWaypoints) return std::numeric_limits<double>::infinity();
  return s_.back() / spec_.speed;
}

namespace {
// The lane change of ReferenceSpec (reference.h).
PathSample LaneChange(const ReferenceSpec& r, double t) {
  PathSample o{};
  const double c = std::cos(r.heading), sn = std::sin(r.heading);
  const double T = r.change_time, tau = std::min(std::max((t - r.start) / T, 0.0), 1.0);
  // sigma and its derivatives in t (zero outside the shift)
  const double u = tau * (1 - tau), inside = tau > 0 && tau < 1 ? 1.0 : 0.0;
  const double sig = tau * tau * tau * tau * (35 - 84 * tau + 70 * tau * tau - 20 * tau * tau * tau);
  const double d1 = inside * 140 * u * u * u / T;
  const double d2 = inside * 420 * u * u * (1 - 2 * tau) / (T * T);
  const double d3 = inside * 840 * u * (1 - 5 * tau + 5 * tau * tau) / (T * T * T);
  const double n[2] = {-sn, c};  // the left normal
  o.p[0] = r.x0 + r.speed * t * c + r.offset * sig * n[0];
  o.p[1] = r.y0 + r.speed * t * sn + r.offset * sig * n[1];
  o.d1[0] = r.speed * c + r.offset * d1 * n[0];
  o.d1[1] = r.speed * sn + r.offset * d1 * n[1];
  for (int i = 0; i < 2; ++i) {
    o.d2[i] = r.offset * d2 * n[i];
    o.d3[i] = r.offset * d3 * n[i];
  }
  return o;
}
}  // namespace

PathSample Reference::Path(double t) const {
  PathSample o{};
  const auto& r = spec_;
  switch (r.type) {
    case RefKind::kLine:
      o.p[0] = r.x0 + r.vx * t;
      o.p[1] = r.y0 + r.vy * t;
      o.d1[0] = r.vx;
      o.d1[1] = r.vy;
      break;
    case RefKind::kSine: {
      const double w = r.omega, sn = std::sin(w * t), cs = std::cos(w * t);
      o.p[0] = r.x0 + r.vx * t;
      o.d1[0] = r.vx;
      o.p[1] = r.y0 + r.amplitude * sn;
      o.d1[1] = r.amplitude * w * cs;
      o.d2[1] = -r.amplitude * w * w * sn;
      o.d3[1] = -r.amplitude * w * w * w * cs;
      break;
    }
    case RefKind::kCircle: {
      const double w = r.omega, a = r.phase + w * t, R = r.radius;
      const double c = std::cos(a), s = std::sin(a);
      o.p[0] = r.cx + R * c;
      o.p[1] = r.cy + R * s;
      o.d1[0] = -R * w * s;
      o.d1[1] = R * w * c;
      o.d2[0] = -R * w * w * c;
      o.d2[1] = -R * w * w * s;
      o.d3[0] = R * w * w * w * s;
      o.d3[1] = -R * w * w * w * c;
      break;
    }
    case RefKind::kLemniscate: {
      const double w = r.omega, a = r.radius, ph = r.phase;
      const double s1 = std::sin(w * t + ph), c1 = std::cos(w * t + ph);
      const double s2 = std::sin(2 * (w * t + ph)), c2 = std::cos(2 * (w * t + ph));
      o.p[0] = r.cx + a * s1;
      o.d1[0] = a * w * c1;
      o.d2[0] = -a * w * w * s1;
      o.d3[0] = -a * w * w * w * c1;
      o.p[1] = r.cy + 0.5 * a * s2;
      o.d1[1] = a * w * c2;
      o.d2[1] = -2.0 * a * w * w * s2;
      o.d3[1] = -4.0 * a * w * w * w * c2;
      break;
    }
    case RefKind::kLaneChange:
      o = LaneChange(r, t);
      break;
    case RefKind::kWaypoints: {
      // travel the spline at constant parameter speed; beyond the end, hold the last point
      const double v = r.speed;
      const double s = std::min(std::max(v * t, 0.0), s_.back());
      // the segment [s_i, s_i+1] holding s: the first knot from s_1 on at or past s, less one
      const size_t i = static_cast<size_t>(std::lower_bound(s_.begin() + 1, s_.end() - 1, s) - s_.begin()) - 1;
      const double h = s_[i + 1] - s_[i], a = s_[i + 1] - s, b = s - s_[i];
      const bool moving = v * t < s_.back();
      for (int c = 0; c < 2; ++c) {
        const double y0 = r.points[i][c], y1 = r.points[i + 1][c];
        const double m0 = m_[c][i], m1 = m_[c][i + 1];
        // S(s) = m0 a^3/(6h) + m1 b^3/(6h) + (y0/h - m0 h/6) a + (y1/h - m1 h/6) b
        o.p[c] = m0 * a * a * a / (6 * h) + m1 * b * b * b / (6 * h) + (y0 / h - m0 * h / 6) * a +
                 (y1 / h - m1 * h / 6) * b;
        if (!moving) continue;
        const double ds = -m0 * a * a / (2 * h) + m1 * b * b / (2 * h) - (y0 / h - m0 * h / 6) +
                          (y1 / h - m1 * h / 6);
        const double dds = m0 * a / h + m1 * b / h;
        const double ddds = (m1 - m0) / h;
        o.d1[c] = ds * v;
        o.d2[c] = dds * v * v;
        o.d3[c] = ddds * v * v * v;
      }
      break;
    }
  }
  return o;
}

RefSample WithHeading(const PathSample& s) {
  RefSample r;
  r.x = s.p[0];
  r.y = s.p[1];
  r.dx = s.d1[0];
  r.dy = s.d1[1];
  r.ddx = s.d2[0];
  r.ddy = s.d2[1];
  const double n = s.d1[0] * s.d1[0] + s.d1[1] * s.d1[1];
  if (n <= 0.0) return r;  // standing still: heading 0 and its derivatives 0
  const double cross = s.d1[0] * s.d2[1] - s.d1[1] * s.d2[0];
  const double dot = s.d1[0] * s.d2[0] + s.d1[1] * s.d2[1];
  const double cross3 = s.d1[0] * s.d3[1] - s.d1[1] * s.d3[0];
  r.theta = std::atan2(s.d1[1], s.d1[0]);
  r.dtheta = cross / n;
  r.ddtheta = cross3 / n - 2.0 * cross * dot / (n * n);
  return r;
}

RefSample Reference::Sample(double t) const { return WithHeading(Path(t)); }

double HeadingUnwrapper::operator()(double wrapped) {
  if (!started_) {
    started_ = true;
    last_ = wrapped;
    return wrapped;
  }
  last_ += WrapAngle(wrapped - last_);
  return last_;
}

}  // namespace wmr
