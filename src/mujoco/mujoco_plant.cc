#include "mujoco_plant.h"

#include <mujoco/mujoco.h>
#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstring>
#include <map>
#include <mutex>
#include <sstream>

#include "mathutil.h"
#include "model_files.h"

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

UniqueMjData MakeData(const mjModel* m) { return UniqueMjData(mj_makeData(m), mj_deleteData); }

// Modification time and size of a model file, so that a changed file is compiled again (empty:
// the file cannot be read).
std::string FileStamp(const std::string& path) {
  struct stat st {};
  if (::stat(path.c_str(), &st) != 0) return std::string();
  return std::to_string(st.st_mtim.tv_sec) + "." + std::to_string(st.st_mtim.tv_nsec) + ":" +
         std::to_string(st.st_size);
}

UniqueMjModel Compile(const std::string& path) {
  // a file that cannot be opened is the environment's doing (moved away, unreadable), unlike
  // one MuJoCo cannot compile; non-blocking, so a FIFO cannot hang the check
  const int fd = ::open(path.c_str(), O_RDONLY | O_NONBLOCK | O_CLOEXEC);
  if (fd < 0)
    throw ModelError("plant.model", path + ": cannot open the model: " + std::strerror(errno),
                     ModelError::Cause::kEnvironment);
  ::close(fd);
  char err[1000] = "";
  tl_warning.clear();
  UniqueMjModel m(nullptr, mj_deleteModel);
  try {
    m.reset(mj_loadXML(path.c_str(), nullptr, err, sizeof err));
  } catch (const std::exception& e) {
    throw ModelError(path + ": " + e.what());
  }
  if (!m) throw ModelError(path + ": cannot load the model: " + err);
  if (err[0]) throw ModelError(path + ": " + err);
  return m;
}

// The compiled models of the process, by path. The XML parser is not re-entrant, and parsing and
// compiling cost tens of milliseconds: each file is compiled once (again if it changes), and
// every plant gets a copy; a pinned one (ModelPin) is used whatever happens to its files.
struct ModelCache {
  struct Compiled {
    std::string stamp;
    UniqueMjModel model;
  };
  struct Pinned {
    int holders;
    UniqueMjModel model;
    std::string identity;
  };
  std::mutex mutex;
  std::map<std::string, Compiled> compiled;
  std::map<std::string, Pinned> pinned;
};

ModelCache& Cache() {
  static ModelCache cache;
  return cache;
}

// A private copy of the compiled model at `path`.
UniqueMjModel LoadModel(const std::string& path) {
  ModelCache& c = Cache();
  std::lock_guard<std::mutex> lock(c.mutex);
  const mjModel* m = nullptr;
  if (const auto pin = c.pinned.find(path); pin != c.pinned.end()) {
    m = pin->second.model.get();
  } else {
    const std::string stamp = FileStamp(path);
    auto it = c.compiled.find(path);
    if (it == c.compiled.end() || it->second.stamp != stamp || stamp.empty())
      it = c.compiled.insert_or_assign(path, ModelCache::Compiled{stamp, Compile(path)}).first;
    m = it->second.model.get();
  }
  UniqueMjModel copy(mj_copyModel(nullptr, m), mj_deleteModel);
  if (!copy) throw ModelError(path + ": cannot copy the compiled model");
  return copy;
}

}  // namespace

ModelPin::ModelPin(const std::string& path) : path_(path) {
  InstallHandlers();
  ModelCache& c = Cache();
  std::lock_guard<std::mutex> lock(c.mutex);
  if (auto it = c.pinned.find(path); it != c.pinned.end()) {
    ++it->second.holders;
    identity_ = it->second.identity;
    return;
  }
  // the files read twice, around the compilation: the same bytes both times, or it compiled others
  for (int attempt = 1;; ++attempt) {
    const std::string before = ModelIdentity(path);
    UniqueMjModel m = Compile(path);
    if (ModelIdentity(path) == before) {
      c.pinned.emplace(path, ModelCache::Pinned{1, std::move(m), before});
      identity_ = before;
      return;
    }
    if (attempt == 3)
      throw ModelError("plant.model", path + ": the model's files changed while it was compiled, 3 times",
                       ModelError::Cause::kEnvironment);
  }
}

ModelPin::~ModelPin() {
  ModelCache& c = Cache();
  std::lock_guard<std::mutex> lock(c.mutex);
  if (auto it = c.pinned.find(path_); it != c.pinned.end() && --it->second.holders == 0) c.pinned.erase(it);
}

std::string MujocoModelPath(const Scenario& s) {
  return s.plant.model.empty() ? std::string(WMR_MODEL_DIR) + "/scene.xml" : s.plant.model;
}

MujocoPlant::MujocoPlant(const Scenario& s) : m_(nullptr, mj_deleteModel), d_(nullptr, mj_deleteData) {
  InstallHandlers();
  const std::string path = MujocoModelPath(s);
  m_ = LoadModel(path);
  FindModelParts(path);
  CheckGeometry(s, path);
  SetPhysicsOptions(s);
  SetMassAndInertia(s, path);
  SetFloor(s.plant, path);
  at_reference_ = s.plant.disturbance_point == PlantSpec::DisturbancePoint::kReference;
  SetInitialState(s.initial);
}

MujocoPlant::~MujocoPlant() {
  if (tl_plant == this) tl_plant = nullptr;
}

// The ids the plant uses, and the structure it relies on (checked, as a model file can change).
void MujocoPlant::FindModelParts(const std::string& path) {
  const mjModel* m = m_.get();
  chassis_ = Id(m, mjOBJ_BODY, "chassis", path);
  site_ = Id(m, mjOBJ_SITE, "axle_mid", path);
  wheel_r_ = Id(m, mjOBJ_JOINT, "wheel_r", path);
  wheel_l_ = Id(m, mjOBJ_JOINT, "wheel_l", path);
  const int act_r = Id(m, mjOBJ_ACTUATOR, "tau_r", path), act_l = Id(m, mjOBJ_ACTUATOR, "tau_l", path);
  const int geom_r = Id(m, mjOBJ_GEOM, "wheel_r", path);
  if (act_r != 0 || act_l != 1) throw ModelError(path + ": actuators tau_r, tau_l must be the first two");
  if (m->jnt_type[0] != mjJNT_FREE || m->jnt_bodyid[0] != chassis_)
    throw ModelError(path + ": the chassis must be on the model's first joint, a free joint");
  if (m->site_bodyid[site_] != chassis_ || m->site_pos[3 * site_] != 0 || m->site_pos[3 * site_ + 1] != 0 ||
      m->site_pos[3 * site_ + 2] != 0)
    throw ModelError(path + ": site axle_mid must sit at the chassis body's origin");
  if (m->geom_type[geom_r] != mjGEOM_SPHERE) throw ModelError(path + ": geom wheel_r must be a sphere");
  qpos_r_ = m->jnt_qposadr[wheel_r_];
  qpos_l_ = m->jnt_qposadr[wheel_l_];
  qvel_r_ = m->jnt_dofadr[wheel_r_];
  qvel_l_ = m->jnt_dofadr[wheel_l_];
  radius_ = m->geom_size[3 * geom_r];
  const int br = m->jnt_bodyid[wheel_r_], bl = m->jnt_bodyid[wheel_l_];
  half_track_ = 0.5 * std::abs(m->body_pos[3 * bl + 1] - m->body_pos[3 * br + 1]);
}

// Geometry is the model's: the scenario's robot must match it.
void MujocoPlant::CheckGeometry(const Scenario& s, const std::string& path) const {
  auto same = [](double a, double b) { return std::abs(a - b) <= 1e-9 * std::max(1.0, std::abs(b)); };
  if (!same(radius_, s.robot.wheel_radius))
    throw ModelError("robot.wheel_radius", "robot.wheel_radius = " + Num(s.robot.wheel_radius) +
                                               " m does not match the wheel radius " + Num(radius_) + " m of " +
                                               path + " (geometry is the model's; change both together)");
  if (!same(half_track_, s.robot.half_track))
    throw ModelError("robot.half_track", "robot.half_track = " + Num(s.robot.half_track) +
                                             " m does not match the half track " + Num(half_track_) + " m of " +
                                             path + " (geometry is the model's; change both together)");
}

void MujocoPlant::SetPhysicsOptions(const Scenario& s) {
  m_->opt.timestep = s.time.physics_step;
  for (int a = 0; a < 2; ++a) {
    m_->actuator_ctrllimited[a] = 1;
    m_->actuator_ctrlrange[2 * a] = -s.robot.torque_limit;
    m_->actuator_ctrlrange[2 * a + 1] = s.robot.torque_limit;
  }
}

// Nominal totals first, then the scenario's uncertainty on every body.
void MujocoPlant::SetMassAndInertia(const Scenario& s, const std::string& path) {
  const UniqueMjData scratch = MakeData(m_.get());
  SetTotals(scratch.get(), s.robot.mass, s.robot.inertia, path);
  for (int b = 1; b < m_->nbody; ++b) {
    m_->body_mass[b] *= s.uncertainty.mass_scale;
    for (int k = 0; k < 3; ++k) m_->body_inertia[3 * b + k] *= s.uncertainty.mass_scale;
  }
  mass_ = s.robot.mass * s.uncertainty.mass_scale;
  inertia_ = s.robot.inertia * s.uncertainty.inertia_scale;
  SetTotals(scratch.get(), mass_, inertia_, path);
  mj_setConst(m_.get(), scratch.get());  // overwrites scratch's qpos, never the live data's
}

// Sets the chassis' mass and inertia so that the model's totals are `mass` and `yaw_inertia`
// (about the axle midpoint, at the reference pose).
void MujocoPlant::SetTotals(mjData* scratch, double mass, double yaw_inertia, const std::string& path) {
  mjModel* m = m_.get();
  double total, izz;
  mj_kinematics(m, scratch);  // qpos0: chassis level at yaw 0
  YawAbout(m, scratch, scratch->site_xpos + 3 * site_, &total, &izz);
  m->body_mass[chassis_] += mass - total;
  if (!(m->body_mass[chassis_] > 0))
    throw ModelError("robot.mass", "robot.mass = " + Num(mass) + " kg leaves no mass for the chassis of " + path);
  mj_kinematics(m, scratch);
  YawAbout(m, scratch, scratch->site_xpos + 3 * site_, &total, &izz);
  // scale the chassis inertia as a whole (its shape stays physical) to hit the yaw total;
  // its inertial frame is level (diaginertia), so its z is world z
  double* I = m->body_inertia + 3 * chassis_;
  const double factor = (I[2] + yaw_inertia - izz) / I[2];
  if (!(factor > 0))
    throw ModelError("robot.inertia", "robot.inertia = " + Num(yaw_inertia) +
                                          " kg m^2 is less than the wheels and the chassis' offset "
                                          "centre of mass alone give in " + path);
  for (int k = 0; k < 3; ++k) I[k] *= factor;
}

// Wheel-floor friction and caster rolling resistance (mujoco_plant.h).
void MujocoPlant::SetFloor(const PlantSpec& p, const std::string& path) {
  mjModel* m = m_.get();
  if (p.wheel_friction > 0) {  // 0: a user's model keeps its own wheel and floor friction
    int top = 0;
    for (int g = 0; g < m->ngeom; ++g) top = std::max(top, m->geom_priority[g]);
    for (const char* name : {"wheel_r", "wheel_l"}) {
      const int g = Id(m, mjOBJ_GEOM, name, path);
      m->geom_friction[3 * g] = p.wheel_friction;
      m->geom_priority[g] = top + 1;
    }
  }
  caster_rolling_ = p.caster_rolling;
  if (caster_rolling_ > 0) {
    caster_ = mj_name2id(m, mjOBJ_GEOM, "caster");
    if (caster_ < 0 || m->geom_type[caster_] != mjGEOM_SPHERE || m->geom_bodyid[caster_] != chassis_)
      throw ModelError("plant.caster_rolling", "plant.caster_rolling needs a sphere geom named caster on the chassis in " + path);
  }
}

// Pose and body-frame speeds, wheels rolling without slip.
void MujocoPlant::SetInitialState(const InitialSpec& i) {
  d_ = MakeData(m_.get());
  mjData* d = d_.get();
  const double z0 = m_->body_pos[3 * chassis_ + 2];
  d->qpos[0] = i.x;
  d->qpos[1] = i.y;
  d->qpos[2] = z0;
  d->qpos[3] = std::cos(0.5 * i.theta);
  d->qpos[4] = 0;
  d->qpos[5] = 0;
  d->qpos[6] = std::sin(0.5 * i.theta);
  d->qvel[0] = i.v * std::cos(i.theta);
  d->qvel[1] = i.v * std::sin(i.theta);
  d->qvel[5] = i.omega;
  d->qvel[qvel_r_] = (i.v + i.omega * half_track_) / radius_;
  d->qvel[qvel_l_] = (i.v - i.omega * half_track_) / radius_;
  theta_unwrapped_ = theta_last_ = i.theta;
  tl_plant = this;  // mj_forward calls the control callback
  try {
    mj_forward(m_.get(), d);
  } catch (...) {
    tl_plant = nullptr;  // this plant is never built: leave no dangling pointer
    throw;
  }
  for (int w = 0; w < mjNWARNING; ++w) warnings_seen_[w] = d->warning[w].number;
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

std::array<double, 2> MujocoPlant::WheelAngles() const { return {d_->qpos[qpos_r_], d_->qpos[qpos_l_]}; }

// Adds the caster's rolling resistance to the chassis wrench (xfrc_applied: force, torque about
// the centre of mass).
void MujocoPlant::CasterRolling(mjData* d, double* f) const {
  const double* R = d->xmat + 9 * chassis_;  // body -> world, row-major
  const double* w = d->qvel + 3;             // body frame
  const double wx = R[0] * w[0] + R[1] * w[1] + R[2] * w[2], wy = R[3] * w[0] + R[4] * w[1] + R[5] * w[2],
               wz = R[6] * w[0] + R[7] * w[1] + R[8] * w[2];
  const double* p = d->geom_xpos + 3 * caster_;
  const double rx = p[0] - d->qpos[0], ry = p[1] - d->qpos[1], rz = p[2] - d->qpos[2];
  const double vx = d->qvel[0] + wy * rz - wz * ry, vy = d->qvel[1] + wz * rx - wx * rz;
  constexpr double kLinearBelow = 1e-3;  // [m/s]
  const double k = caster_rolling_ * caster_load_ / std::max(std::hypot(vx, vy), kLinearBelow);
  const double fx = -k * vx, fy = -k * vy;
  const double* c = d->xipos + 3 * chassis_;
  const double ax = p[0] - c[0], ay = p[1] - c[1], az = p[2] - m_->geom_size[3 * caster_] - c[2];
  f[0] += fx;
  f[1] += fy;
  f[3] += -az * fy;
  f[4] += az * fx;
  f[5] += ax * fy - ay * fx;
}

double MujocoPlant::CasterLoad() const {
  double n = 0, force[6];
  for (int i = 0; i < d_->ncon; ++i) {
    if (d_->contact[i].geom1 != caster_ && d_->contact[i].geom2 != caster_) continue;
    mj_contactForce(m_.get(), d_.get(), i, force);
    n += force[0];
  }
  return n;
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
  if (caster_rolling_ > 0) CasterRolling(d, f);
}

void MujocoPlant::Step(const WheelTorques& tau, const Vec3& d, double /*dt*/) {
  if (!failure_.empty()) return;
  tau_ = tau;
  dist_ = d;
  tl_plant = this;
  tl_warning.clear();
  const double t = d_->time;
  try {
    mj_step(m_.get(), d_.get());
  } catch (const std::exception& e) {
    failure_ = "t = " + Num(t) + " s: " + e.what();
    return;
  }
  if (std::string warning = NewWarning(t); !warning.empty()) {
    failure_ = std::move(warning);
    return;
  }
  if (caster_rolling_ > 0) caster_load_ = CasterLoad();
  const double th = Heading();
  theta_unwrapped_ += WrapAngle(th - theta_last_);
  theta_last_ = th;
}

std::string MujocoPlant::NewWarning(double t) const {
  for (int w = 0; w < mjNWARNING; ++w)
    if (d_->warning[w].number > warnings_seen_[w])
      return "MuJoCo warning at t = " + Num(t) + " s: " + kWarningNames[w] +
             (tl_warning.empty() ? std::string() : " (" + tl_warning + ")");
  if (!tl_warning.empty()) return "MuJoCo warning at t = " + Num(t) + " s: " + tl_warning;
  return std::string();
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
  const UniqueMjData scratch = MakeData(m_.get());
  mj_kinematics(m_.get(), scratch.get());
  ModelTotals t{};
  YawAbout(m_.get(), scratch.get(), scratch->site_xpos + 3 * site_, &t.mass, &t.yaw_inertia);
  t.wheel_radius = radius_;
  t.half_track = half_track_;
  return t;
}

UniqueMjData MujocoPlant::CopyData() const {
  UniqueMjData copy = MakeData(m_.get());
  mj_copyData(copy.get(), m_.get(), d_.get());
  return copy;
}

}  // namespace wmr
