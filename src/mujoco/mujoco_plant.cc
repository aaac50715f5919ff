#include "mujoco_plant.h"

#include <mujoco/mujoco.h>

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstring>
#include <iomanip>
#include <locale>
#include <map>
#include <mutex>
#include <sstream>

#include "ground.h"
#include "mathutil.h"
#include "mj_memory.h"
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
    if (!MujocoMemoryInstalled()) throw std::logic_error("MuJoCo's allocator is not the plant's");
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

UniqueMjData MakeData(const mjModel* m) { return UniqueMjData(mj_makeData(m), mj_deleteData); }

// The mjData a model's checks use as scratch; when MuJoCo cannot make it, `first` runs before the
// failure is thrown (it reports the model's naming problems, as the checks would without it).
template <class F>
UniqueMjData MakeDataOrFirst(const mjModel* m, F first) {
  try {
    return MakeData(m);
  } catch (const std::exception&) {
    first();
    throw;
  }
}

// The compiled models of the process, by path. The XML parser is not re-entrant, and parsing and
// compiling cost tens of milliseconds: each model is compiled once (again when any file it reads
// changes: they are read, never blocking, for every plant) and every plant gets a copy; a pinned
// one (ModelPin) is used whatever happens to its files.
struct ModelCache {
  struct Compiled {
    std::vector<ModelFile> files;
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

bool SameFiles(const std::vector<ModelFile>& a, const std::vector<ModelFile>& b) {
  if (a.size() != b.size()) return false;
  for (std::size_t i = 0; i < a.size(); ++i)
    if (a[i].path != b[i].path || a[i].text != b[i].text) return false;
  return true;
}

// A private copy of the compiled model at `path`.
UniqueMjModel LoadModel(const std::string& path) {
  ModelCache& c = Cache();
  {
    std::lock_guard<std::mutex> lock(c.mutex);
    if (const auto pin = c.pinned.find(path); pin != c.pinned.end()) {
      UniqueMjModel copy(mj_copyModel(nullptr, pin->second.model.get()), mj_deleteModel);
      if (!copy) throw ModelError(path + ": cannot copy the compiled model");
      return copy;
    }
  }
  std::vector<ModelFile> files = ReadModelFiles(path);
  std::lock_guard<std::mutex> lock(c.mutex);
  auto it = c.compiled.find(path);
  if (it == c.compiled.end() || !SameFiles(it->second.files, files)) {
    UniqueMjModel model = CompileModelFiles(path, files);
    it = c.compiled.insert_or_assign(path, ModelCache::Compiled{std::move(files), std::move(model)}).first;
  }
  UniqueMjModel copy(mj_copyModel(nullptr, it->second.model.get()), mj_deleteModel);
  if (!copy) throw ModelError(path + ": cannot copy the compiled model");
  return copy;
}

std::string JoinMessages(const std::vector<ModelProblem>& problems) {
  std::string s;
  for (const auto& p : problems) s += (s.empty() ? "" : "\n") + p.message;
  return s;
}

bool Same(double a, double b) { return std::abs(a - b) <= 1e-9 * std::max(1.0, std::abs(b)); }

// [m/s] a sticking wheel whose contact slips faster than this slides; a sliding one whose slip
// falls below kSlideOff sticks again (MuJoCo's soft contact creeps about 0.5 mm/s while it holds)
constexpr double kSlideOn = 0.02, kSlideOff = 0.005;

// for messages: 4 significant digits
std::string Short(double v) {
  std::ostringstream o;
  o.imbue(std::locale::classic());
  o << std::setprecision(4) << v;
  return o.str();
}
std::string Deg(double rad) { return Short(rad * 180 / M_PI); }

}  // namespace

ModelError::ModelError(std::vector<ModelProblem> problems, Cause cause)
    : ExternalError(cause, JoinMessages(problems)), problems_(std::move(problems)) {}

RobotParams RobotFromModel(const Scenario& s) {
  const std::string path = MujocoModelPath(s);
  const UniqueMjModel m = LoadModel(path);
  std::vector<ModelProblem> problems;
  const UniqueMjData d = MakeDataOrFirst(m.get(), [&] {
    FindModelParts(m.get(), s.plant.names, path, &problems);
    if (!problems.empty()) throw ModelError(std::move(problems));
  });
  const ModelParts parts = FindModelParts(m.get(), s.plant.names, path, &problems, d.get());
  if (!problems.empty()) throw ModelError(std::move(problems));
  ReferencePose(m.get(), d.get(), parts);
  const ModelRobot robot = RobotOfModel(m.get(), d.get(), parts);
  // the analytic model (and the controllers' own) puts the centre of mass on the forward axis
  // through the axle midpoint: a model whose centre lies beside it is not that robot, and its
  // lateral offset would be dropped without a word
  if (std::abs(robot.com_lateral) > kMaxComLateral * parts.half_track) {
    std::ostringstream side;
    side.imbue(std::locale::classic());
    side << std::setprecision(3) << std::abs(robot.com_lateral);
    throw ModelError("robot.from_model",
                     "the model's centre of mass lies " + side.str() + " m to the " +
                         (robot.com_lateral > 0 ? "left" : "right") +
                         " of the axle midpoint's forward axis (more than " + FormatDouble(100 * kMaxComLateral) +
                         " % of the half track): the analytic model has no lateral offset; centre the robot "
                         "(its driven wheels either side of it), or give its parameters without robot.from_model");
  }
  RobotParams r = s.robot;
  r.mass = robot.mass;
  r.inertia = robot.yaw_inertia;
  r.wheel_radius = parts.wheel_radius;
  r.half_track = parts.half_track;
  r.com_offset = robot.com_offset;
  return r;
}

// The model is compiled from the bytes its identity hashes (they go to MuJoCo in memory), so
// nothing changed under the compilation.
ModelPin::ModelPin(const std::string& path) : path_(path) {
  InstallHandlers();
  ModelCache& c = Cache();
  {
    std::lock_guard<std::mutex> lock(c.mutex);
    if (auto it = c.pinned.find(path); it != c.pinned.end()) {
      ++it->second.holders;
      identity_ = it->second.identity;
      return;
    }
  }
  const std::vector<ModelFile> files = ReadModelFiles(path);
  UniqueMjModel m = CompileModelFiles(path, files);
  std::lock_guard<std::mutex> lock(c.mutex);
  auto [it, fresh] = c.pinned.emplace(path, ModelCache::Pinned{0, std::move(m), ModelIdentity(files)});
  ++it->second.holders;
  identity_ = it->second.identity;
}

ModelPin::~ModelPin() {
  ModelCache& c = Cache();
  std::lock_guard<std::mutex> lock(c.mutex);
  if (auto it = c.pinned.find(path_); it != c.pinned.end() && --it->second.holders == 0) c.pinned.erase(it);
}

std::string MujocoModelPath(const Scenario& s) {
  return s.plant.model.empty() ? std::string(WMR_MODEL_DIR) + "/scene.xml" : s.plant.model;
}

std::array<WheelTraction, 2> StaticTraction(const Scenario& given) {
  Scenario s = given;
  s.initial.v = s.initial.omega = 0;
  s.disturbances.clear();
  MujocoPlant p(s);
  const double dt = s.time.physics_step;
  for (long k = 0; k < std::lround(0.5 / dt) && p.Failure().empty(); ++k) p.Step({0, 0}, {0, 0, 0}, dt);
  std::array<WheelTraction, 2> out;
  for (int w = 0; w < 2; ++w)
    out[w] = {p.WheelLoad(w), p.WheelFriction(w), p.parts().wheel_radius, p.WheelSpinInertia(w)};
  return out;
}

// The wheel joint's diagonal of the mass matrix: the wheel body's inertia about the axis plus the
// joint's armature (nothing hangs below a wheel).
double MujocoPlant::WheelSpinInertia(int wheel) const { return m_->dof_M0[wheel == 0 ? qvel_r_ : qvel_l_]; }

std::string ContactOptions(const Scenario& s) {
  const UniqueMjModel m = LoadModel(MujocoModelPath(s));
  static const char* cones[] = {"pyramidal", "elliptic"};
  static const char* integrators[] = {"Euler", "RK4", "implicit"};
  static const char* solvers[] = {"PGS", "CG", "Newton"};
  auto name = [](const char* const* names, int n, int v) { return v >= 0 && v < n ? std::string(names[v]) : Num(v); };
  return "cone " + name(cones, 2, m->opt.cone) + ", impratio " + Num(m->opt.impratio) + ", integrator " +
         name(integrators, 3, m->opt.integrator) + ", solver " + name(solvers, 3, m->opt.solver) +
         ", noslip_iterations " + std::to_string(m->opt.noslip_iterations) + " (the model's); timestep " +
         Num(s.time.physics_step) + " s (time.physics_step, set by the plant)";
}

MujocoPlant::MujocoPlant(const Scenario& s) : m_(nullptr, mj_deleteModel), d_(nullptr, mj_deleteData) {
  InstallHandlers();
  const std::string path = MujocoModelPath(s);
  m_ = LoadModel(path);
  // One mjData (megabytes, zeroed when made): scratch for the checks and the model's edits until
  // SetInitialState resets it as the live data; nothing before that may treat it as live.
  d_ = MakeDataOrFirst(m_.get(), [&] { FindParts(s, path); });
  FindParts(s, path);
  CheckGeometry(s, path);
  SetPhysicsOptions(s);
  SetMassAndInertia(s, path);
  SetFloor(s.plant, path);
  at_reference_ = s.plant.disturbance_point == PlantSpec::DisturbancePoint::kReference;
  max_tilt_deg_ = s.limits.max_tilt;
  max_tilt_ = s.limits.max_tilt * M_PI / 180;
  max_slip_ = s.limits.max_wheel_slip;
  slip_time_ = s.limits.wheel_slip_time;
  for (int g = 0; g < m_->ngeom; ++g) slide_priority_ = std::max(slide_priority_, m_->geom_priority[g] + 1);
  for (int w = 0; w < 2; ++w) {
    slide_[w].priority = m_->geom_priority[parts_.wheel_geom[w]];
    slide_[w].condim = m_->geom_condim[parts_.wheel_geom[w]];
  }
  jac_.assign(6 * m_->nv, 0.0);
  minv_.assign(3 * m_->nv, 0.0);
  SetInitialState(s.initial);
  CheckGround(path);
  WheelLoads();
}

// The robot stands on a floor under gravity (ground.h). A plant that fails here is never built:
// it leaves no dangling pointer for the control callback.
void MujocoPlant::CheckGround(const std::string& path) {
  std::string why;
  try {
    why = GroundProblem(m_.get(), d_.get(), Robot());
  } catch (...) {
    tl_plant = nullptr;
    throw;
  }
  if (!why.empty()) {
    tl_plant = nullptr;
    throw ModelError(path + ": " + why);
  }
  for (int w = 0; w < mjNWARNING; ++w) warnings_seen_[w] = d_->warning[w].number;
}

RobotBodies MujocoPlant::Robot() const {
  return {chassis_, {m_->jnt_bodyid[parts_.wheel[0]], m_->jnt_bodyid[parts_.wheel[1]]}};
}

MujocoPlant::~MujocoPlant() {
  if (tl_plant == this) tl_plant = nullptr;
}

// The parts the plant uses, through plant.names, with every problem of the model at once
// (robot_model.h); the caster only with rolling resistance.
void MujocoPlant::FindParts(const Scenario& s, const std::string& path) {
  const mjModel* m = m_.get();
  std::vector<ModelProblem> problems;
  parts_ = FindModelParts(m, s.plant.names, path, &problems, d_.get());
  if (s.plant.caster_rolling > 0) CheckCaster(s.plant, path, &problems);
  if (!problems.empty()) throw ModelError(std::move(problems));
  chassis_ = parts_.base;
  qpos_r_ = m->jnt_qposadr[parts_.wheel[0]];
  qpos_l_ = m->jnt_qposadr[parts_.wheel[1]];
  qvel_r_ = m->jnt_dofadr[parts_.wheel[0]];
  qvel_l_ = m->jnt_dofadr[parts_.wheel[1]];
  radius_ = parts_.wheel_radius;
  half_track_ = parts_.half_track;
}

void MujocoPlant::CheckCaster(const PlantSpec& p, const std::string& path, std::vector<ModelProblem>* problems) {
  const mjModel* m = m_.get();
  caster_ = p.names.caster.empty() ? -1 : mj_name2id(m, mjOBJ_GEOM, p.names.caster.c_str());
  if (caster_ < 0) {
    problems->push_back({"plant.names.caster", path + ": the model has no geom '" + p.names.caster +
                                                   "', which plant.caster_rolling acts on"});
  } else if (m->geom_type[caster_] != mjGEOM_SPHERE || m->geom_bodyid[caster_] != parts_.base) {
    problems->push_back({"plant.caster_rolling",
                         path + ": plant.caster_rolling needs the caster geom '" + p.names.caster +
                             "' to be a sphere fixed to the base (a caster with joints of its own rolls in "
                             "MuJoCo: give its geom rolling friction, condim 6, instead)"});
  }
}

// Geometry is the model's: the scenario's robot must match it (with robot.from_model the
// scenario loader has copied the model's values, so a mismatch means it was not resolved).
void MujocoPlant::CheckGeometry(const Scenario& s, const std::string& path) const {
  std::vector<ModelProblem> problems;
  auto check = [&](const char* key, double given, double model, const char* what, const char* unit) {
    if (Same(model, given)) return;
    problems.push_back({key, std::string(key) + " = " + Num(given) + " " + unit + " does not match the " + what + " " +
                                 Num(model) + " " + unit + " of " + path +
                                 (s.robot.from_model ? " (robot.from_model: the scenario loader takes the model's)"
                                                     : " (geometry is the model's; change both together)")});
  };
  check("robot.wheel_radius", s.robot.wheel_radius, radius_, "wheel radius", "m");
  check("robot.half_track", s.robot.half_track, half_track_, "half track", "m");
  if (s.robot.from_model) {
    ReferencePose(m_.get(), d_.get(), parts_);
    const ModelRobot r = RobotOfModel(m_.get(), d_.get(), parts_);
    check("robot.mass", s.robot.mass, r.mass, "mass", "kg");
    check("robot.inertia", s.robot.inertia, r.yaw_inertia, "yaw inertia", "kg m^2");
    check("robot.com_offset", s.robot.com_offset, r.com_offset, "centre-of-mass offset", "m");
  }
  if (!problems.empty()) throw ModelError(std::move(problems));
}

void MujocoPlant::SetPhysicsOptions(const Scenario& s) {
  m_->opt.timestep = s.time.physics_step;
  for (int side = 0; side < 2; ++side) {
    const int a = parts_.actuator[side];
    const double limit = s.robot.torque_limit / parts_.torque_per_ctrl[side];
    // with the motors on the torque at the wheel is theirs, which may pass the command's limit
    // (braking against the back-EMF, friction): MuJoCo must not clip it where the analytic plant
    // does not; the command is clipped by the runner either way
    m_->actuator_ctrllimited[a] = s.robot.motor.enabled ? 0 : 1;
    m_->actuator_ctrlrange[2 * a] = -limit;
    m_->actuator_ctrlrange[2 * a + 1] = limit;
    const double gear = std::abs(m_->actuator_gear[6 * a]);  // the force range is before the gear
    if (m_->actuator_forcelimited[a] && (gear * m_->actuator_forcerange[2 * a] > -s.robot.torque_limit ||
                                         gear * m_->actuator_forcerange[2 * a + 1] < s.robot.torque_limit))
      throw ModelError("robot.torque_limit", "robot.torque_limit = " + Num(s.robot.torque_limit) +
                                                 " N m is beyond the forcerange of actuator '" +
                                                 mj_id2name(m_.get(), mjOBJ_ACTUATOR, a) + "' in " + MujocoModelPath(s));
  }
}

// Nominal totals first, then the scenario's uncertainty on every body.
void MujocoPlant::SetMassAndInertia(const Scenario& s, const std::string& path) {
  mjData* scratch = d_.get();  // reset by SetInitialState
  SetTotals(scratch, s.robot.mass, s.robot.inertia, path);
  for (int b = 1; b < m_->nbody; ++b) {
    m_->body_mass[b] *= s.uncertainty.mass_scale;
    for (int k = 0; k < 3; ++k) m_->body_inertia[3 * b + k] *= s.uncertainty.mass_scale;
  }
  mass_ = s.robot.mass * s.uncertainty.mass_scale;
  inertia_ = s.robot.inertia * s.uncertainty.inertia_scale;
  SetTotals(scratch, mass_, inertia_, path);
  mj_setConst(m_.get(), scratch);  // overwrites scratch's qpos; the live state is set after
}

// Sets the base's mass and inertia so that the model's totals are `mass` and `yaw_inertia`
// (about the reference point, at the reference pose).
void MujocoPlant::SetTotals(mjData* scratch, double mass, double yaw_inertia, const std::string& path) {
  mjModel* m = m_.get();
  ReferencePose(m, scratch, parts_);  // base level at yaw 0
  m->body_mass[chassis_] += mass - RobotOfModel(m, scratch, parts_).mass;
  if (!(m->body_mass[chassis_] > 0))
    throw ModelError("robot.mass", "robot.mass = " + Num(mass) + " kg leaves no mass for the base body of " + path);
  ReferencePose(m, scratch, parts_);
  const double izz = RobotOfModel(m, scratch, parts_).yaw_inertia;
  // scale the base's inertia as a whole (its shape stays physical) to hit the yaw total: its
  // own world zz scales with it
  double* I = m->body_inertia + 3 * chassis_;
  const double* R = scratch->ximat + 9 * chassis_;
  const double own = R[6] * R[6] * I[0] + R[7] * R[7] * I[1] + R[8] * R[8] * I[2];
  const double factor = (own + yaw_inertia - izz) / own;
  if (!(factor > 0))
    throw ModelError("robot.inertia", "robot.inertia = " + Num(yaw_inertia) +
                                          " kg m^2 is less than the wheels and the base's offset "
                                          "centre of mass alone give in " + path);
  for (int k = 0; k < 3; ++k) I[k] *= factor;
}

// Wheel-floor friction and caster rolling resistance (mujoco_plant.h).
void MujocoPlant::SetFloor(const PlantSpec& p, const std::string& path) {
  mjModel* m = m_.get();
  if (p.wheel_friction > 0) {  // 0: a user's model keeps its own wheel and floor friction
    int top = 0;
    for (int g = 0; g < m->ngeom; ++g) top = std::max(top, m->geom_priority[g]);
    for (const int g : parts_.wheel_geom) {
      m->geom_friction[3 * g] = p.wheel_friction;
      m->geom_priority[g] = top + 1;
    }
  }
  caster_rolling_ = p.caster_rolling;  // its geom: FindParts
  (void)path;
}

// Pose and body-frame speeds, wheels rolling without slip; the base level, at the model's height.
void MujocoPlant::SetInitialState(const InitialSpec& i) {
  mjData* d = d_.get();
  mj_resetData(m_.get(), d);  // as made: the checks used it as scratch
  const double z0 = m_->body_pos[3 * chassis_ + 2];
  double* q = d->qpos + parts_.free_qpos;
  double* w = d->qvel + parts_.free_dof;
  q[0] = i.x;
  q[1] = i.y;
  q[2] = z0;
  q[3] = std::cos(0.5 * i.theta);
  q[4] = 0;
  q[5] = 0;
  q[6] = std::sin(0.5 * i.theta);
  w[0] = i.v * std::cos(i.theta);
  w[1] = i.v * std::sin(i.theta);
  w[5] = i.omega;
  if (!parts_.reference_at_origin) {  // the base origin from the reference point's pose and speed
    const double c = std::cos(i.theta), sn = std::sin(i.theta), *r = parts_.reference;
    const double rx = c * r[0] - sn * r[1], ry = sn * r[0] + c * r[1];  // reference offset, world
    q[0] -= rx;
    q[1] -= ry;
    w[0] += i.omega * ry;  // v_origin = v_ref + omega z x (origin - ref)
    w[1] -= i.omega * rx;
  }
  d->qvel[qvel_r_] = parts_.forward[0] * (i.v + i.omega * half_track_) / radius_;
  d->qvel[qvel_l_] = parts_.forward[1] * (i.v - i.omega * half_track_) / radius_;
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
  const double* q = d_->qpos + parts_.free_qpos + 3;  // w, x, y, z
  return std::atan2(2 * (q[0] * q[3] + q[1] * q[2]), 1 - 2 * (q[2] * q[2] + q[3] * q[3]));
}

State MujocoPlant::Measure() const {
  // From qpos/qvel directly (current after mj_step, unlike the derived xpos, cvel): the free
  // joint sits at the base origin; qvel[0:3] is its world-frame linear velocity, qvel[3:6] the
  // body-frame angular velocity. The reference point is the origin, or offset from it by
  // parts_.reference (base frame): p = o + R r, v = v_o + omega x R r.
  const double* q = d_->qpos + parts_.free_qpos + 3;
  const double* v = d_->qvel + parts_.free_dof;
  // world z-row of the rotation matrix of quaternion q
  const double r20 = 2 * (q[1] * q[3] - q[0] * q[2]), r21 = 2 * (q[2] * q[3] + q[0] * q[1]);
  const double r22 = 1 - 2 * (q[1] * q[1] + q[2] * q[2]);
  const double wz = r20 * v[3] + r21 * v[4] + r22 * v[5];
  const double* o = d_->qpos + parts_.free_qpos;
  if (parts_.reference_at_origin) return {o[0], o[1], theta_unwrapped_, v[0], v[1], wz};
  double R[9], w[3], p[3];
  mju_quat2Mat(R, q);
  mju_rotVecMat(w, v + 3, R);              // angular velocity, world
  mju_rotVecMat(p, parts_.reference, R);   // reference offset, world
  return {o[0] + p[0], o[1] + p[1], theta_unwrapped_, v[0] + w[1] * p[2] - w[2] * p[1], v[1] + w[2] * p[0] - w[0] * p[2],
          wz};
}

std::array<double, 2> MujocoPlant::WheelAngles() const {
  return {parts_.forward[0] * d_->qpos[qpos_r_], parts_.forward[1] * d_->qpos[qpos_l_]};
}

std::array<double, 2> MujocoPlant::WheelSpeeds() const {
  return {parts_.forward[0] * d_->qvel[qvel_r_], parts_.forward[1] * d_->qvel[qvel_l_]};
}

// Adds the caster's rolling resistance to the chassis wrench (xfrc_applied: force, torque about
// the centre of mass).
void MujocoPlant::CasterRolling(mjData* d, double* f) const {
  const double* R = d->xmat + 9 * chassis_;  // body -> world, row-major
  const double* w = d->qvel + parts_.free_dof + 3;  // body frame
  const double* o = d->qpos + parts_.free_qpos;
  const double* vo = d->qvel + parts_.free_dof;
  const double wx = R[0] * w[0] + R[1] * w[1] + R[2] * w[2], wy = R[3] * w[0] + R[4] * w[1] + R[5] * w[2],
               wz = R[6] * w[0] + R[7] * w[1] + R[8] * w[2];
  const double* p = d->geom_xpos + 3 * caster_;
  const double rx = p[0] - o[0], ry = p[1] - o[1], rz = p[2] - o[2];
  const double vx = vo[0] + wy * rz - wz * ry, vy = vo[1] + wz * rx - wx * rz;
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

void MujocoPlant::ContactSlip(const mjModel* m, const mjData* d, int wheel, int i, double v[3]) const {
  const mjContact& c = d->contact[i];
  const int nv = m->nv;
  const int own = Robot().wheels[wheel];
  const int other = m->geom_bodyid[c.geom1] == own ? m->geom_bodyid[c.geom2] : m->geom_bodyid[c.geom1];
  double* jw = jac_.data();
  double* jo = jac_.data() + 3 * nv;
  mj_jac(m, d, jw, nullptr, c.pos, own);
  if (other > 0) mj_jac(m, d, jo, nullptr, c.pos, other);
  for (int k = 0; k < 3; ++k) {
    v[k] = 0;
    for (int j = 0; j < nv; ++j) v[k] += (jw[k * nv + j] - (other > 0 ? jo[k * nv + j] : 0)) * d->qvel[j];
  }
  const double vn = v[0] * c.frame[0] + v[1] * c.frame[1] + v[2] * c.frame[2];
  for (int k = 0; k < 3; ++k) v[k] -= vn * c.frame[k];
}

// Before a step, from the contacts of the last one and the velocities now (file comment of the
// header). A sliding wheel's geom is frictionless and outranks every geom, so the contact is.
void MujocoPlant::ChooseSlide() {
  const mjModel* m = m_.get();
  const mjData* d = d_.get();
  const RobotBodies robot = Robot();
  double slip[2] = {0, 0};
  bool touching[2] = {false, false};
  for (int i = 0; i < d->ncon; ++i) {
    const int w = GroundedWheel(m, d->contact[i], robot);
    if (w < 0) continue;
    double v[3];
    ContactSlip(m, d, w, i, v);
    touching[w] = true;
    slip[w] = std::max(slip[w], mju_norm3(v));
  }
  for (int w = 0; w < 2; ++w) {
    WheelSlide& s = slide_[w];
    const bool was = s.sliding;
    if (!touching[w] || s.mu <= 0) s.sliding = false;
    else if (!s.sliding && slip[w] > kSlideOn) s.sliding = true;
    else if (s.sliding && (slip[w] < kSlideOff || s.holds)) s.sliding = false;
    s.holds = false;
    if (s.sliding == was) continue;
    const int g = parts_.wheel_geom[w];
    m_->geom_priority[g] = s.sliding ? slide_priority_ : s.priority;
    m_->geom_condim[g] = s.sliding ? 1 : s.condim;
  }
}

// Coulomb's kinetic friction of each sliding wheel at its contacts, against the slip there: mu N
// shared among its contacts, at most what stops the slip in this step (explicit, it must not
// reverse it).
void MujocoPlant::SlideFriction(const mjModel* m, mjData* d) {
  const RobotBodies robot = Robot();
  int count[2] = {0, 0};
  for (int i = 0; i < d->ncon; ++i)
    if (const int w = GroundedWheel(m, d->contact[i], robot); w >= 0) ++count[w];
  const int nv = m->nv;
  for (int i = 0; i < d->ncon; ++i) {
    const int w = GroundedWheel(m, d->contact[i], robot);
    if (w < 0 || !slide_[w].sliding) continue;
    double v[3];
    ContactSlip(m, d, w, i, v);  // leaves the wheel's point Jacobian in jac_
    const double s = mju_norm3(v);
    if (!(s > 0)) continue;
    const double dir[3] = {v[0] / s, v[1] / s, v[2] / s};
    double* row = minv_.data();
    double* x = minv_.data() + nv;
    const int other = m->geom_bodyid[d->contact[i].geom1] == robot.wheels[w] ? m->geom_bodyid[d->contact[i].geom2]
                                                                              : m->geom_bodyid[d->contact[i].geom1];
    for (int j = 0; j < nv; ++j) {
      row[j] = 0;
      for (int k = 0; k < 3; ++k) row[j] += dir[k] * (jac_[k * nv + j] - (other > 0 ? jac_[(3 + k) * nv + j] : 0));
    }
    mj_solveM(m, d, x, row, 1);
    const double inv_mass = mju_dot(row, x, nv);  // [1/kg] of the slip direction
    // the slip the motors add over the step (their torques through M^-1): what holding the wheel
    // takes beyond stopping its slip now
    double* motors = minv_.data() + 2 * nv;
    for (int j = 0; j < nv; ++j) motors[j] = 0;
    for (int side = 0; side < 2; ++side) {
      const int a = parts_.actuator[side];
      motors[m->jnt_dofadr[parts_.wheel[side]]] =
          d->ctrl[a] * m->actuator_gear[6 * a] * m->actuator_gainprm[mjNGAIN * a];
    }
    mj_solveM(m, d, x, motors, 1);
    const double driven = mju_dot(row, x, nv);  // [m/s^2] along the slip
    const double hold = (s / m->opt.timestep + driven) / inv_mass;  // [N] that stops the slip in this step
    const double kinetic = slide_[w].mu * slide_[w].load / count[w];
    slide_[w].holds = hold <= kinetic;  // the floor can hold the wheel: it sticks from the next step
    const double f = std::clamp(hold, 0.0, kinetic);
    double force[3] = {-f * dir[0], -f * dir[1], -f * dir[2]}, torque[3] = {0, 0, 0};
    double point[3] = {d->contact[i].pos[0], d->contact[i].pos[1], d->contact[i].pos[2]};
    mj_applyFT(m, d, force, torque, point, robot.wheels[w], d->qfrc_applied);
    if (other > 0) {
      for (double& k : force) k = -k;
      mj_applyFT(m, d, force, torque, point, other, d->qfrc_applied);
    }
  }
}

// Each wheel's normal force of the step just taken, and, while it sticks, the friction MuJoCo
// mixed for its contact (the coefficient it slides with).
void MujocoPlant::WheelLoads() {
  const mjModel* m = m_.get();
  const RobotBodies robot = Robot();
  double load[2] = {0, 0};
  for (int i = 0; i < d_->ncon; ++i) {
    const mjContact& c = d_->contact[i];
    const int w = GroundedWheel(m, c, robot);
    if (w < 0) continue;
    double f[6];
    mj_contactForce(m, d_.get(), i, f);
    load[w] += f[0];
    if (!slide_[w].sliding && c.dim >= 3) slide_[w].mu = c.friction[0];
  }
  for (int w = 0; w < 2; ++w) slide_[w].load = load[w];
}

void MujocoPlant::ApplyControl(const mjModel_* m, mjData_* d) {
  d->ctrl[parts_.actuator[0]] = tau_.right / parts_.torque_per_ctrl[0];
  d->ctrl[parts_.actuator[1]] = tau_.left / parts_.torque_per_ctrl[1];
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
    double p[3];
    ReferencePoint(m, d, parts_, p);
    const double* c = d->xipos + 3 * chassis_;
    const double rx = p[0] - c[0], ry = p[1] - c[1], rz = p[2] - c[2];
    f[3] = -rz * fy;
    f[4] = rz * fx;
    f[5] += rx * fy - ry * fx;
  }
  if (caster_rolling_ > 0) CasterRolling(d, f);
  if (slide_[0].sliding || slide_[1].sliding || qfrc_dirty_) {
    mju_zero(d->qfrc_applied, m->nv);  // MuJoCo never clears it
    qfrc_dirty_ = slide_[0].sliding || slide_[1].sliding;
    SlideFriction(m, d);
  }
}

void MujocoPlant::Fail(FailureReason reason, std::string what) {
  failure_reason_ = reason;
  failure_ = std::move(what);
}

void MujocoPlant::Step(const WheelTorques& tau, const Vec3& d, double /*dt*/) {
  if (!failure_.empty()) return;
  tau_ = tau;
  dist_ = d;
  tl_plant = this;
  tl_warning.clear();
  const double t = d_->time;
  ChooseSlide();
  try {
    mj_step(m_.get(), d_.get());
  } catch (const std::exception& e) {
    return Fail(FailureReason::kEngine, "t = " + Num(t) + " s: " + e.what());
  }
  if (std::string warning = NewWarning(t); !warning.empty()) return Fail(FailureReason::kEngine, std::move(warning));
  if (caster_rolling_ > 0) caster_load_ = CasterLoad();
  WheelLoads();
  if (!CheckContact(t)) return;
  const double th = Heading();
  theta_unwrapped_ += WrapAngle(th - theta_last_);
  theta_last_ = th;
}

double MujocoPlant::Tilt() const {
  const double* q = d_->qpos + parts_.free_qpos + 3;  // w, x, y, z
  const double r22 = 1 - 2 * (q[1] * q[1] + q[2] * q[2]);  // world z of the base's z axis
  return std::acos(std::clamp(r22, -1.0, 1.0));
}

std::array<double, 2> MujocoPlant::LongitudinalSlip() const {
  const State s = Measure();
  const double v = s.xdot * std::cos(s.theta) + s.ydot * std::sin(s.theta);
  return {v + s.thetadot * half_track_ - radius_ * (parts_.forward[0] * d_->qvel[qvel_r_]),
          v - s.thetadot * half_track_ - radius_ * (parts_.forward[1] * d_->qvel[qvel_l_])};
}

// t: the time at the start of the step just taken. A tilted robot has tipped over, whether or
// not its wheels still touch; one without a driven wheel on the floor has pitched onto its caster
// (tip_over) while another part touches, else lifted off.
bool MujocoPlant::CheckContact(double t) {
  const double now = d_->time;
  if (const double tilt = Tilt(); tilt > max_tilt_) {
    Fail(FailureReason::kTipOver, "the robot tipped over: its chassis tilted " + Deg(tilt) +
                                      " degrees from upright at t = " + Num(now) + " s (limits.max_tilt " +
                                      FormatDouble(max_tilt_deg_) + ")");
    return false;
  }
  if (WheelOnGround(m_.get(), d_.get(), Robot())) {
    airborne_from_ = -1;
  } else if (airborne_from_ < 0) {
    airborne_from_ = t;
  } else if (now - airborne_from_ > kMaxAirborne) {
    // still on its caster (or chassis): it rocked over onto it, the driven wheels lifted (a
    // nose-dive after a wheelie, at full torque), which is a tip-over, not a flight
    if (OtherPartOnGround(m_.get(), d_.get(), Robot())) {
      Fail(FailureReason::kTipOver, "the robot pitched onto its caster: no driven wheel touched the floor from t = " +
                                        Num(airborne_from_) + " s to t = " + Num(now) + " s, its other parts on it " +
                                        "(tilt " + Deg(Tilt()) + " degrees)");
    } else {
      Fail(FailureReason::kAirborne, "the robot left the floor: no part of it touched the floor from t = " +
                                         Num(airborne_from_) + " s to t = " + Num(now) + " s (tilt " + Deg(Tilt()) +
                                         " degrees)");
    }
    return false;
  }
  if (max_slip_ <= 0) return true;
  const std::array<double, 2> slip = LongitudinalSlip();
  for (int w = 0; w < 2; ++w) {
    if (!(std::abs(slip[w]) > max_slip_)) {
      slipping_from_[w] = -1;
      continue;
    }
    if (slipping_from_[w] < 0) slipping_from_[w] = t;
    if (now - slipping_from_[w] > slip_time_) {
      Fail(FailureReason::kWheelSlip, std::string("the ") + (w == 0 ? "right" : "left") + " wheel slipped faster than " +
                                          "limits.max_wheel_slip " + FormatDouble(max_slip_) + " m/s from t = " +
                                          Num(slipping_from_[w]) + " s to t = " + Num(now) + " s (" +
                                          Short(std::abs(slip[w])) + " m/s at the end)");
      return false;
    }
  }
  return true;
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
  out[0] = s.xdot * sn - s.ydot * c;
  const std::array<double, 2> slip = LongitudinalSlip();
  out[1] = slip[0];
  out[2] = slip[1];
  out[3] = d_->ncon;
  const double along = d[0] * c + d[1] * sn;
  out[4] = along * c;
  out[5] = along * sn;
}

ModelTotals MujocoPlant::Totals() const {
  const UniqueMjData scratch = MakeData(m_.get());
  ReferencePose(m_.get(), scratch.get(), parts_);
  const ModelRobot r = RobotOfModel(m_.get(), scratch.get(), parts_);
  return {r.mass, r.yaw_inertia, radius_, half_track_, r.com_offset};
}

std::array<std::array<double, 3>, 2> MujocoPlant::WheelContactForces() const {
  const mjModel* m = m_.get();
  const RobotBodies robot = Robot();
  std::array<std::array<double, 3>, 2> f{};
  for (int i = 0; i < d_->ncon; ++i) {
    const mjContact& c = d_->contact[i];
    for (int w = 0; w < 2; ++w) {
      const bool on1 = m->geom_bodyid[c.geom1] == robot.wheels[w], on2 = m->geom_bodyid[c.geom2] == robot.wheels[w];
      if (!on1 && !on2) continue;
      // in the contact frame, whose normal points from geom1 to geom2: the force on geom2
      mjtNum local[6];
      mj_contactForce(m, d_.get(), i, local);
      const double sign = on2 ? 1.0 : -1.0;
      for (int k = 0; k < 3; ++k)
        f[w][k] += sign * (local[0] * c.frame[k] + local[1] * c.frame[3 + k] + local[2] * c.frame[6 + k]);
    }
  }
  return f;
}

MujocoPlant::Values MujocoPlant::Qpos() const { return {d_->qpos, m_->nq}; }
MujocoPlant::Values MujocoPlant::Qvel() const { return {d_->qvel, m_->nv}; }

UniqueMjData MujocoPlant::CopyData() const {
  UniqueMjData copy = MakeData(m_.get());
  mj_copyData(copy.get(), m_.get(), d_.get());
  return copy;
}

}  // namespace wmr
