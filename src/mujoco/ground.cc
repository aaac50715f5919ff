#include "ground.h"

#include <mujoco/mujoco.h>

#include <cmath>
#include <memory>
#include <sstream>

namespace wmr {

namespace {

bool IsWheel(const mjModel* m, int geom, const RobotBodies& r) {
  const int b = m->geom_bodyid[geom];
  return b == r.wheels[0] || b == r.wheels[1];
}

bool OfRobot(const mjModel* m, int geom, const RobotBodies& r) {
  return m->body_rootid[m->geom_bodyid[geom]] == m->body_rootid[r.chassis];
}

// The wheel (0, 1) a contact joins to the ground, or -1.
int GroundedWheel(const mjModel* m, const mjContact& c, const RobotBodies& r) {
  for (const auto& [wheel, other] : {std::pair{c.geom1, c.geom2}, std::pair{c.geom2, c.geom1}})
    if (IsWheel(m, wheel, r) && !OfRobot(m, other, r)) return m->geom_bodyid[wheel] == r.wheels[0] ? 0 : 1;
  return -1;
}

}  // namespace

std::string GroundProblem(const mjModel* m, const mjData* d, const RobotBodies& r) {
  const double* g = m->opt.gravity;
  if (!(g[0] == 0 && g[1] == 0 && g[2] < 0)) {
    std::ostringstream o;
    o << "gravity is (" << g[0] << " " << g[1] << " " << g[2]
      << ") m/s^2: the plant needs it straight down, (0 0 -g) with g > 0 (option gravity in the model)";
    return o.str();
  }
  // collision at the pose with a margin of kGroundGap on the wheels, on copies: a floor is a geom
  // outside the robot, below a wheel (contact normal within 45 degrees of vertical), that the
  // wheel can collide with (contype/conaffinity), at most kGroundGap away
  std::unique_ptr<mjModel, void (*)(mjModel*)> mc(mj_copyModel(nullptr, m), mj_deleteModel);
  std::unique_ptr<mjData, void (*)(mjData*)> dc(mj_makeData(mc.get()), mj_deleteData);
  for (int geom = 0; geom < mc->ngeom; ++geom)
    if (IsWheel(mc.get(), geom, r)) mc->geom_margin[geom] = std::max(mc->geom_margin[geom], kGroundGap);
  mju_copy(dc->qpos, d->qpos, m->nq);
  mj_fwdPosition(mc.get(), dc.get());
  bool on[2] = {false, false};
  for (int i = 0; i < dc->ncon; ++i) {
    const mjContact& c = dc->contact[i];
    const int w = GroundedWheel(mc.get(), c, r);
    if (w >= 0 && c.dist <= kGroundGap && std::abs(c.frame[2]) >= std::sqrt(0.5)) on[w] = true;
  }
  if (on[0] && on[1]) return {};
  std::ostringstream o;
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

}  // namespace wmr
