#include "mujoco_plant.h"

#include <mujoco/mujoco.h>
#include <sys/stat.h>

#include <cmath>
#include <cstring>
#include <map>
#include <mutex>
#include <sstream>

#include "mathutil.h"

#ifndef WMR_MODEL_DIR
#error "WMR_MODEL_DIR must point at models/"
#endif

namespace wmr {

namespace {

// the plant stepping on this thread, for the process-wide control callback
thread_local MujocoPlant* tl_plant = nullptr;
// the last MuJoCo warning raised on this thread
thread_local std::string tl_warning;

void ControlCallback(const mjModel* m, mjData* d) {
  if (tl_plant && tl_plant->data() == d) tl_plant->ApplyControl(m, d);
}

void ErrorHandler(const char* msg) { throw std::runtime_error(std::string("MuJoCo error: ") + msg); }
void WarningHandler(const char* msg) { tl_warning = msg; }

void InstallHandlers() {
  static std::once_flag once;
  std::call_once(once, [] {
    mjcb_control = ControlCallback;
    mju_user_error = ErrorHandler;
    mju_user_warning = WarningHandler;
  });
}

const char* kWarningNames[mjNWARNING] = {"inertia (near) singular", "contact list full",
                                         "constraint list full",   "visual geom list full",
                                         "bad qpos (NaN/Inf/huge)", "bad qvel (NaN/Inf/huge)",
                                         "bad qacc (NaN/Inf/huge)", "bad ctrl (NaN/Inf/huge)"};

std::string Num(double v) {
  std::ostringstream o;
  o.precision(12);
  o << v;
  return o.str();
}

// Yaw inertia about the vertical through point p, at the model's reference pose (data after
// mj_kinematics at qpos0), and total mass.
void YawAbout(const mjModel* m, const mjData* d, const double p[3], double* mass, double* izz) {
  *mass = 0;
  *izz = 0;
  for (int b = 1; b < m->nbody; ++b) {
    const double* R = d->ximat + 9 * b;  // inertial frame -> world, row-major
    const double* I = m->body_inertia + 3 * b;
    const double dx = d->xipos[3 * b] - p[0], dy = d->xipos[3 * b + 1] - p[1];
    // world zz element of R diag(I) R^T, plus the parallel-axis term
    *izz += R[6] * R[6] * I[0] + R[7] * R[7] * I[1] + R[8] * R[8] * I[2] + m->body_mass[b] * (dx * dx + dy * dy);
    *mass += m->body_mass[b];
  }
}

int Id(const mjModel* m, int type, const char* name, const std::string& path) {
  const int id = mj_name2id(m, type, name);
  if (id < 0) throw ModelError(path + ": the model has no " + name + " (the MuJoCo plant needs it)");
  return id;
}

}  // namespace

std::string MujocoModelPath(const Scenario& s) {
  return s.plant.model.empty() ? std::string(WMR_MODEL_DIR) + "/scene.xml" : s.plant.model;
}

MujocoPlant::MujocoPlant(const Scenario& s) {
  InstallHandlers();
  const std::string path = MujocoModelPath(s);
  {
    // The XML parser is not re-entrant, and parsing and compiling cost tens of milliseconds: each
    // file is compiled once per process (again if it changes) and every plant gets a copy.
    static std::mutex load_mutex;
    static std::map<std::string, std::pair<std::string, mjModel*>> compiled;  // path -> (stamp, model)
    std::lock_guard<std::mutex> lock(load_mutex);
    struct stat st {};
    const std::string stamp = ::stat(path.c_str(), &st) == 0
                                  ? std::to_string(st.st_mtim.tv_sec) + "." + std::to_string(st.st_mtim.tv_nsec) +
                                        ":" + std::to_string(st.st_size)
                                  : std::string();
    auto it = compiled.find(path);
    if (it == compiled.end() || it->second.first != stamp || stamp.empty()) {
      char err[1000] = "";
      tl_warning.clear();
      mjModel* loaded = nullptr;
      try {
        loaded = mj_loadXML(path.c_str(), nullptr, err, sizeof err);
      } catch (const std::exception& e) {
        throw ModelError(path + ": " + e.what());
      }
      if (!loaded) throw ModelError(path + ": cannot load the model: " + err);
      if (err[0]) {
        mj_deleteModel(loaded);
        throw ModelError(path + ": " + err);
      }
      if (it != compiled.end()) mj_deleteModel(it->second.second);
      it = compiled.insert_or_assign(path, std::make_pair(stamp, loaded)).first;
    }
    m_ = mj_copyModel(nullptr, it->second.second);
    if (!m_) throw ModelError(path + ": cannot copy the compiled model");
  }
  try {
    chassis_ = Id(m_, mjOBJ_BODY, "chassis", path);
    site_ = Id(m_, mjOBJ_SITE, "axle_mid", path);
    wheel_r_ = Id(m_, mjOBJ_JOINT, "wheel_r", path);
    wheel_l_ = Id(m_, mjOBJ_JOINT, "wheel_l", path);
    const int act_r = Id(m_, mjOBJ_ACTUATOR, "tau_r", path), act_l = Id(m_, mjOBJ_ACTUATOR, "tau_l", path);
    const int geom_r = Id(m_, mjOBJ_GEOM, "wheel_r", path);
    if (act_r != 0 || act_l != 1) throw ModelError(path + ": actuators tau_r, tau_l must be the first two");
    if (m_->jnt_type[0] != mjJNT_FREE || m_->jnt_bodyid[0] != chassis_)
      throw ModelError(path + ": the chassis must be on the model's first joint, a free joint");
    if (m_->site_bodyid[site_] != chassis_ || m_->site_pos[3 * site_] != 0 || m_->site_pos[3 * site_ + 1] != 0 ||
        m_->site_pos[3 * site_ + 2] != 0)
      throw ModelError(path + ": site axle_mid must sit at the chassis body's origin");
    if (m_->geom_type[geom_r] != mjGEOM_SPHERE) throw ModelError(path + ": geom wheel_r must be a sphere");
    qvel_r_ = m_->jnt_dofadr[wheel_r_];
    qvel_l_ = m_->jnt_dofadr[wheel_l_];

    // geometry must match the scenario's robot
    radius_ = m_->geom_size[3 * geom_r];
    const int br = m_->jnt_bodyid[wheel_r_], bl = m_->jnt_bodyid[wheel_l_];
    half_track_ = 0.5 * std::abs(m_->body_pos[3 * bl + 1] - m_->body_pos[3 * br + 1]);
    const double half_track = half_track_;
    auto same = [](double a, double b) { return std::abs(a - b) <= 1e-9 * std::max(1.0, std::abs(b)); };
    if (!same(radius_, s.robot.wheel_radius))
      throw ModelError("robot.wheel_radius", "robot.wheel_radius = " + Num(s.robot.wheel_radius) +
                                                 " m does not match the wheel radius " + Num(radius_) + " m of " +
                                                 path + " (geometry is the model's; change both together)");
    if (!same(half_track, s.robot.half_track))
      throw ModelError("robot.half_track", "robot.half_track = " + Num(s.robot.half_track) +
                                               " m does not match the half track " + Num(half_track) + " m of " +
                                               path + " (geometry is the model's; change both together)");

    m_->opt.timestep = s.time.physics_step;
    for (int a = 0; a < 2; ++a) {
      m_->actuator_ctrllimited[a] = 1;
      m_->actuator_ctrlrange[2 * a] = -s.robot.torque_limit;
      m_->actuator_ctrlrange[2 * a + 1] = s.robot.torque_limit;
    }

    // masses and inertias: nominal totals, then the scenario's uncertainty
    mjData* scratch = mj_makeData(m_);
    auto set_totals = [&](double mass, double yaw) {
      mj_kinematics(m_, scratch);  // qpos0: chassis level at yaw 0
      double total, izz;
      YawAbout(m_, scratch, scratch->site_xpos + 3 * site_, &total, &izz);
      m_->body_mass[chassis_] += mass - total;
      if (!(m_->body_mass[chassis_] > 0))
        throw ModelError("robot.mass", "robot.mass = " + Num(mass) + " kg leaves no mass for the chassis of " + path);
      mj_kinematics(m_, scratch);
      YawAbout(m_, scratch, scratch->site_xpos + 3 * site_, &total, &izz);
      // scale the chassis inertia as a whole (its shape stays physical) to hit the yaw total;
      // its inertial frame is level (diaginertia), so its z is world z
      double* I = m_->body_inertia + 3 * chassis_;
      const double factor = (I[2] + yaw - izz) / I[2];
      if (!(factor > 0))
        throw ModelError("robot.inertia", "robot.inertia = " + Num(yaw) + " kg m^2 is less than the wheels and the chassis' offset "
                         "centre of mass alone give in " + path);
      for (int k = 0; k < 3; ++k) I[k] *= factor;
    };
    set_totals(s.robot.mass, s.robot.inertia);
    for (int b = 1; b < m_->nbody; ++b) {
      m_->body_mass[b] *= s.uncertainty.mass_scale;
      for (int k = 0; k < 3; ++k) m_->body_inertia[3 * b + k] *= s.uncertainty.mass_scale;
    }
    set_totals(s.robot.mass * s.uncertainty.mass_scale, s.robot.inertia * s.uncertainty.inertia_scale);
    mj_setConst(m_, scratch);  // overwrites scratch's qpos, never the live data's
    mj_deleteData(scratch);
    mass_ = s.robot.mass * s.uncertainty.mass_scale;
    at_reference_ = s.plant.disturbance_point == PlantSpec::DisturbancePoint::kReference;
    inertia_ = s.robot.inertia * s.uncertainty.inertia_scale;

    // initial state: pose and body-frame speeds, wheels rolling without slip
    d_ = mj_makeData(m_);
    const InitialSpec& i = s.initial;
    const double z0 = m_->body_pos[3 * chassis_ + 2];
    d_->qpos[0] = i.x;
    d_->qpos[1] = i.y;
    d_->qpos[2] = z0;
    d_->qpos[3] = std::cos(0.5 * i.theta);
    d_->qpos[4] = 0;
    d_->qpos[5] = 0;
    d_->qpos[6] = std::sin(0.5 * i.theta);
    d_->qvel[0] = i.v * std::cos(i.theta);
    d_->qvel[1] = i.v * std::sin(i.theta);
    d_->qvel[5] = i.omega;
    d_->qvel[qvel_r_] = (i.v + i.omega * half_track) / radius_;
    d_->qvel[qvel_l_] = (i.v - i.omega * half_track) / radius_;
    theta_unwrapped_ = theta_last_ = i.theta;
    tl_plant = this;
    mj_forward(m_, d_);
    for (int w = 0; w < mjNWARNING; ++w) warnings_seen_[w] = d_->warning[w].number;
  } catch (...) {
    if (d_) mj_deleteData(d_);
    mj_deleteModel(m_);
    d_ = nullptr;
    m_ = nullptr;
    throw;
  }
}

MujocoPlant::~MujocoPlant() {
  if (tl_plant == this) tl_plant = nullptr;
  if (d_) mj_deleteData(d_);
  if (m_) mj_deleteModel(m_);
}

double MujocoPlant::Heading() const {
  const double* q = d_->qpos + 3;  // w, x, y, z
  return std::atan2(2 * (q[0] * q[3] + q[1] * q[2]), 1 - 2 * (q[2] * q[2] + q[3] * q[3]));
}

State MujocoPlant::Measure() const {
  // From qpos/qvel directly (current after mj_step, unlike the derived xpos, cvel): the free
  // joint sits at the chassis origin = the axle midpoint; qvel[0:3] is its world-frame linear
  // velocity, qvel[3:6] the body-frame angular velocity.
  const double* q = d_->qpos + 3;
  // world z-row of the rotation matrix of quaternion q
  const double r20 = 2 * (q[1] * q[3] - q[0] * q[2]), r21 = 2 * (q[2] * q[3] + q[0] * q[1]);
  const double r22 = 1 - 2 * (q[1] * q[1] + q[2] * q[2]);
  const double wz = r20 * d_->qvel[3] + r21 * d_->qvel[4] + r22 * d_->qvel[5];
  return {d_->qpos[0], d_->qpos[1], theta_unwrapped_, d_->qvel[0], d_->qvel[1], wz};
}

void MujocoPlant::ApplyControl(const mjModel_* /*m*/, mjData_* d) {
  d->ctrl[0] = tau_.right;
  d->ctrl[1] = tau_.left;
  // xfrc_applied acts at the chassis' centre of mass; a force F at the axle midpoint p is that
  // force plus the moment (p - com) x F about it (what mj_applyFT would add)
  double* f = d->xfrc_applied + 6 * chassis_;
  const double fx = mass_ * dist_[0], fy = mass_ * dist_[1];
  f[0] = fx;
  f[1] = fy;
  f[2] = 0;
  f[3] = 0;
  f[4] = 0;
  f[5] = inertia_ * dist_[2];
  if (at_reference_) {
    const double* p = d->site_xpos + 3 * site_;
    const double* c = d->xipos + 3 * chassis_;
    const double rx = p[0] - c[0], ry = p[1] - c[1], rz = p[2] - c[2];
    f[3] = -rz * fy;
    f[4] = rz * fx;
    f[5] += rx * fy - ry * fx;
  }
}

void MujocoPlant::Step(const WheelTorques& tau, const Vec3& d, double /*dt*/) {
  if (!failure_.empty()) return;
  tau_ = tau;
  dist_ = d;
  tl_plant = this;
  tl_warning.clear();
  const double t = d_->time;
  try {
    mj_step(m_, d_);
  } catch (const std::exception& e) {
    failure_ = "t = " + Num(t) + " s: " + e.what();
    return;
  }
  for (int w = 0; w < mjNWARNING; ++w) {
    if (d_->warning[w].number > warnings_seen_[w]) {
      failure_ = "MuJoCo warning at t = " + Num(t) + " s: " + kWarningNames[w] +
                 (tl_warning.empty() ? std::string() : " (" + tl_warning + ")");
      return;
    }
  }
  if (!tl_warning.empty()) {
    failure_ = "MuJoCo warning at t = " + Num(t) + " s: " + tl_warning;
    return;
  }
  const double th = Heading();
  theta_unwrapped_ += WrapAngle(th - theta_last_);
  theta_last_ = th;
}

void MujocoPlant::ExtraValues(const Vec3& d, double* out) const {
  const State s = Measure();
  const double c = std::cos(s.theta), sn = std::sin(s.theta);
  const double v = s.xdot * c + s.ydot * sn;
  out[0] = s.xdot * sn - s.ydot * c;
  out[1] = v + s.thetadot * half_track_ - radius_ * d_->qvel[qvel_r_];
  out[2] = v - s.thetadot * half_track_ - radius_ * d_->qvel[qvel_l_];
  out[3] = d_->ncon;
  const double along = d[0] * c + d[1] * sn;
  out[4] = along * c;
  out[5] = along * sn;
}

ModelTotals MujocoPlant::Totals() const {
  mjData* scratch = mj_makeData(m_);
  mj_kinematics(m_, scratch);
  ModelTotals t{};
  YawAbout(m_, scratch, scratch->site_xpos + 3 * site_, &t.mass, &t.yaw_inertia);
  t.wheel_radius = radius_;
  t.half_track = half_track_;
  mj_deleteData(scratch);
  return t;
}

}  // namespace wmr
