#include "bare_step.h"

#include <mujoco/mujoco.h>

#include <chrono>

namespace wmr {

double BareStepSeconds(const MujocoPlant& p, const std::vector<WheelTorques>& tau, const std::vector<Vec3>& dist,
                       long steps) {
  using Clock = std::chrono::steady_clock;
  const mjModel* m = p.model();
  const UniqueMjData data = p.CopyData();
  mjData* d = data.get();
  const ModelParts& parts = p.parts();
  const int chassis = parts.base;
  const ModelTotals totals = p.Totals();
  const double mass = totals.mass, inertia = totals.yaw_inertia;
  const auto t0 = Clock::now();
  for (long k = 0; k < steps; ++k) {
    d->ctrl[parts.actuator[0]] = tau[k].right / parts.torque_per_ctrl[0];
    d->ctrl[parts.actuator[1]] = tau[k].left / parts.torque_per_ctrl[1];
    double* f = d->xfrc_applied + 6 * chassis;
    f[0] = mass * dist[k][0];
    f[1] = mass * dist[k][1];
    f[5] = inertia * dist[k][2];
    mj_step(m, d);
  }
  return std::chrono::duration<double>(Clock::now() - t0).count();
}

}  // namespace wmr
