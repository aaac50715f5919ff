#include "ground.h"

#include <mujoco/mujoco.h>

#include <algorithm>
#include <cmath>
#include <sstream>
#include <utility>
#include <vector>

namespace wmr {

namespace {

bool IsWheel(const mjModel* m, int geom, const RobotBodies& r) {
  const int b = m->geom_bodyid[geom];
  return b == r.wheels[0] || b == r.wheels[1];
}

bool OfRobot(const mjModel* m, int geom, const RobotBodies& r) {
  return m->body_rootid[m->geom_bodyid[geom]] == m->body_rootid[r.chassis];
}

}  // namespace

int GroundedWheel(const mjModel* m, const mjContact& c, const RobotBodies& r) {
  for (const auto& [wheel, other] : {std::pair{c.geom1, c.geom2}, std::pair{c.geom2, c.geom1}})
    if (IsWheel(m, wheel, r) && !OfRobot(m, other, r)) return m->geom_bodyid[wheel] == r.wheels[0] ? 0 : 1;
  return -1;
}

std::string GroundProblem(mjModel* m, mjData* d, const RobotBodies& r) {
  const double* g = m->opt.gravity;
  if (!(g[0] == 0 && g[1] == 0 && g[2] < 0)) {
    std::ostringstream o;
    o << "gravity is (" << g[0] << " " << g[1] << " " << g[2]
      << ") m/s^2: the plant needs it straight down, (0 0 -g) with g > 0 (option gravity in the model)";
    return o.str();
  }
  // collision at the pose with a margin of kGroundGap on the wheels: a floor is a geom outside
  // the robot, below a wheel (contact normal within 45 degrees of vertical), that the wheel can
  // collide with (contype/conaffinity), at most kGroundGap away. On the plant's own model and
  // data (a second mjData would double the run's memory), both restored after.
  std::vector<std::pair<int, mjtNum>> margins;
  for (int geom = 0; geom < m->ngeom; ++geom)
    if (IsWheel(m, geom, r)) {
      margins.emplace_back(geom, m->geom_margin[geom]);
      m->geom_margin[geom] = std::max(m->geom_margin[geom], kGroundGap);
    }
  mj_fwdPosition(m, d);
  bool on[2] = {false, false};
  // [rad] per wheel, its most level contact below it (a kerb beside a wheel on a level floor is not
  // its floor); the floor's tilt is the larger of the two
  double level[2] = {M_PI, M_PI};
  for (int i = 0; i < d->ncon; ++i) {
    const mjContact& c = d->contact[i];
    const int w = GroundedWheel(m, c, r);
    if (w >= 0 && c.dist <= kGroundGap && std::abs(c.frame[2]) >= std::sqrt(0.5)) {
      on[w] = true;
      level[w] = std::min(level[w], std::acos(std::min(1.0, std::abs(c.frame[2]))));
    }
  }
  const double tilt = std::max(level[0], level[1]);
  for (const auto& [geom, margin] : margins) m->geom_margin[geom] = margin;
  mj_forward(m, d);
  std::ostringstream o;
  // planar motion, as the analytic model and the controllers assume: a slope is gravity along the
  // floor, refused as a tilted gravity is
  constexpr double kLevel = 0.5 * M_PI / 180;  // [rad]
  if (on[0] && on[1] && tilt > kLevel) {
    o << "the floor under the driven wheels is tilted " << tilt * 180 / M_PI
      << " degrees: the plant is planar and needs a level floor (a slope puts gravity along it)";
    return o.str();
  }
  if (on[0] && on[1]) return {};
  o << "the robot has no floor: at its initial pose " << (on[0] || on[1] ? "only one driven wheel" : "neither driven wheel")
    << " is within " << kGroundGap * 100 << " cm of a geom below it that it can collide with "
    << "(a model of the robot alone, without a floor, lets it fall; models/scene.xml is the robot on its floor)";
  return o.str();
}

bool WheelOnGround(const mjModel* m, const mjData* d, const RobotBodies& r) {
  for (int i = 0; i < d->ncon; ++i)
    if (GroundedWheel(m, d->contact[i], r) >= 0) return true;
  return false;
}

bool OtherPartOnGround(const mjModel* m, const mjData* d, const RobotBodies& r) {
  for (int i = 0; i < d->ncon; ++i) {
    const mjContact& c = d->contact[i];
    for (const auto& [part, other] : {std::pair{c.geom1, c.geom2}, std::pair{c.geom2, c.geom1}})
      if (OfRobot(m, part, r) && !IsWheel(m, part, r) && !OfRobot(m, other, r)) return true;
  }
  return false;
}

}  // namespace wmr
