#include "robot_model.h"

#include <mujoco/mujoco.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <memory>

namespace wmr {

namespace {

constexpr double kAxisTol = 1e-6;  // an axis is along another when |cos| >= 1 - this
constexpr double kPosTol = 1e-6;   // [m] positions that must coincide
const char* const kEmptySite = "; an empty plant.names.reference_site takes the midpoint of the wheel joints";

std::string Fmt(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.6g", std::abs(v) < 1e-12 ? 0.0 : v);
  return buf;
}
std::string Vec(const double v[3]) { return "(" + Fmt(v[0]) + ", " + Fmt(v[1]) + ", " + Fmt(v[2]) + ")"; }
std::string Quote(const char* name) { return std::string("'") + (name ? name : "") + "'"; }

// world vector -> base frame (R row-major base -> world)
void ToBase(const double* R, const double* v, double out[3]) {
  for (int i = 0; i < 3; ++i) out[i] = R[i] * v[0] + R[3 + i] * v[1] + R[6 + i] * v[2];
}

// Distance of point c from the line through a along the unit vector u.
double OffAxis(const double* c, const double* a, const double* u) {
  double w[3] = {c[0] - a[0], c[1] - a[1], c[2] - a[2]};
  const double along = w[0] * u[0] + w[1] * u[1] + w[2] * u[2];
  for (int i = 0; i < 3; ++i) w[i] -= along * u[i];
  return std::sqrt(w[0] * w[0] + w[1] * w[1] + w[2] * w[2]);
}

const char* GeomType(int type) {
  static const char* names[] = {"plane", "height field", "sphere", "capsule", "ellipsoid", "cylinder", "box", "mesh"};
  return type >= 0 && type < 8 ? names[type] : "geom";
}

const char* JointType(int type) {
  static const char* names[] = {"free", "ball", "slide", "hinge"};
  return type >= 0 && type < 4 ? names[type] : "unknown";
}

// Looks parts up by name and records what is wrong, each problem with its key.
struct Finder {
  const mjModel* m;
  const std::string& path;
  std::vector<ModelProblem>* problems;

  void Add(const std::string& key, const std::string& msg) const { problems->push_back({key, path + ": " + msg}); }
  std::string Name(int type, int id) const { return Quote(mj_id2name(m, type, id)); }

  // The id of the `kind` named `name`, or -1 with a problem at `key` listing what the model has.
  int Find(int type, const std::string& kind, const std::string& name, const std::string& key,
           const std::string& hint = "") const {
    const int id = name.empty() ? -1 : mj_name2id(m, type, name.c_str());
    if (id >= 0) return id;
    const int count = type == mjOBJ_BODY    ? m->nbody
                      : type == mjOBJ_JOINT ? m->njnt
                      : type == mjOBJ_GEOM  ? m->ngeom
                      : type == mjOBJ_SITE  ? m->nsite
                                            : m->nu;
    std::string have;
    int listed = 0;
    for (int i = 0; i < count; ++i) {
      const char* n = mj_id2name(m, type, i);
      if (!n || !*n) continue;
      if (++listed > 12) {
        have += ", ...";
        break;
      }
      have += (have.empty() ? "" : ", ") + std::string(n);
    }
    const std::string looked = name.empty() ? "no " + kind + " name given" : "the model has no " + kind + " '" + name + "'";
    const std::string plural = kind == "body" ? "bodies" : kind + "s";
    Add(key, looked + " (its " + plural + ": " + (have.empty() ? "none named" : have) + ")" + hint);
    return -1;
  }
};

// Whether `body` hangs from `base` with no joint on the bodies between.
bool FixedTo(const mjModel* m, int body, int base) {
  for (int b = m->body_parentid[body]; b != base; b = m->body_parentid[b])
    if (b <= 0 || m->body_jntnum[b] > 0) return false;
  return true;
}

bool FindBase(const Finder& f, const ModelNames& n, ModelParts& p) {
  const mjModel* m = f.m;
  p.base = f.Find(mjOBJ_BODY, "body", n.base, "plant.names.base");
  if (p.base < 0) return false;
  const int j = m->body_jntadr[p.base];
  if (m->body_jntnum[p.base] < 1 || m->jnt_type[j] != mjJNT_FREE) {
    f.Add("plant.names.base", "body '" + n.base + "' is not on a free joint: the base must float (<freejoint/>)");
    return false;
  }
  p.free_qpos = m->jnt_qposadr[j];
  p.free_dof = m->jnt_dofadr[j];
  return true;
}

void FindWheel(const Finder& f, int side, const std::string& name, const std::string& key, bool base_ok, ModelParts& p) {
  const mjModel* m = f.m;
  const int j = f.Find(mjOBJ_JOINT, "joint", name, key);
  if (j < 0) return;
  const int body = m->jnt_bodyid[j];
  if (m->jnt_type[j] != mjJNT_HINGE)
    f.Add(key, "joint '" + name + "' is a " + JointType(m->jnt_type[j]) + " joint; a driven wheel turns on a hinge");
  else if (base_ok && !FixedTo(m, body, p.base))
    f.Add(key, "joint '" + name + "' is not on a body fixed to the base " + f.Name(mjOBJ_BODY, p.base) +
                   " (no other joint may lie between the base and the wheel)");
  else if (m->body_jntnum[body] != 1)
    f.Add(key, "the body of joint '" + name + "' has other joints besides it: a wheel body turns on its one hinge");
  else if (m->jnt_limited[j])
    f.Add(key, "joint '" + name + "' has a range (limited): a wheel turns without end");
  else
    p.wheel[side] = j;
}

void FindActuator(const Finder& f, int side, const std::string& name, const std::string& key,
                  const std::string& wheel_key, ModelParts& p) {
  const mjModel* m = f.m;
  const int a = f.Find(mjOBJ_ACTUATOR, "actuator", name, key);
  if (a < 0) return;
  bool ok = true;
  if (m->actuator_trntype[a] != mjTRN_JOINT) {
    f.Add(key, "actuator '" + name + "' does not act on a joint; the plant needs a torque motor on the wheel joint");
    ok = false;
  } else if (p.wheel[side] >= 0 && m->actuator_trnid[2 * a] != p.wheel[side]) {
    f.Add(key, "actuator '" + name + "' drives joint " + f.Name(mjOBJ_JOINT, m->actuator_trnid[2 * a]) + ", not " +
                   f.Name(mjOBJ_JOINT, p.wheel[side]) + " (" + wheel_key + ")");
    ok = false;
  }
  if (m->actuator_dyntype[a] != mjDYN_NONE || m->actuator_gaintype[a] != mjGAIN_FIXED ||
      m->actuator_biastype[a] != mjBIAS_NONE) {
    f.Add(key, "actuator '" + name + "' is not a torque motor (<motor>): it has activation dynamics, a bias (a "
                   "position or velocity servo) or a non-constant gain, and the plant commands torques");
    ok = false;
  }
  const double scale = m->actuator_gear[6 * a] * m->actuator_gainprm[mjNGAIN * a];
  if (ok && scale == 0) {
    f.Add(key, "actuator '" + name + "' has gear x gain 0: it can apply no torque");
    ok = false;
  }
  if (!ok) return;
  p.actuator[side] = a;
  p.torque_per_ctrl[side] = scale;  // signed until the axis is known (CheckAxes)
}

// The contact geom of a wheel and its rolling radius about the joint axis.
double WheelRadius(const Finder& f, const mjData* d, int side, const std::string& key, ModelParts& p) {
  const mjModel* m = f.m;
  const int j = p.wheel[side], body = m->jnt_bodyid[j];
  std::vector<int> touching;
  for (int g = 0; g < m->ngeom; ++g)
    if (m->geom_bodyid[g] == body && (m->geom_contype[g] || m->geom_conaffinity[g])) touching.push_back(g);
  const std::string joint = f.Name(mjOBJ_JOINT, j);
  if (touching.size() != 1) {
    std::string list;
    for (int g : touching) list += (list.empty() ? "" : ", ") + f.Name(mjOBJ_GEOM, g);
    f.Add(key, touching.empty() ? "the body of joint " + joint + " has no geom that collides (contype or conaffinity "
                                  "non-zero): nothing of the wheel touches the floor"
                                : "the body of joint " + joint + " has " + std::to_string(touching.size()) +
                                      " geoms that collide (" + list + "): the plant needs one contact geom per wheel "
                                      "(make the others visual: contype=\"0\" conaffinity=\"0\")");
    return 0;
  }
  const int g = touching[0];
  const double* u = d->xaxis + 3 * j;
  const double* a = d->xanchor + 3 * j;
  const std::string geom = f.Name(mjOBJ_GEOM, g);
  if (const double off = OffAxis(d->geom_xpos + 3 * g, a, u); off > kPosTol)
    f.Add(key, "geom " + geom + " is centred " + Fmt(off) + " m off the axis of joint " + joint + " (an eccentric wheel)");
  const int type = m->geom_type[g];
  if (type == mjGEOM_SPHERE) return p.wheel_geom[side] = g, m->geom_size[3 * g];
  if (type == mjGEOM_CYLINDER || type == mjGEOM_CAPSULE) {
    const double* R = d->geom_xmat + 9 * g;
    if (std::abs(R[2] * u[0] + R[5] * u[1] + R[8] * u[2]) < 1 - kAxisTol)
      f.Add(key, std::string(GeomType(type)) + " " + geom + " does not lie along the axis of joint " + joint +
                     " (its length must be the wheel's width)");
    return p.wheel_geom[side] = g, m->geom_size[3 * g];
  }
  if (type == mjGEOM_MESH) {  // the farthest vertex from the axis: the tread of a convex wheel
    const int mesh = m->geom_dataid[g];
    const double* R = d->geom_xmat + 9 * g;
    const double* c = d->geom_xpos + 3 * g;
    double r = 0;
    for (int v = m->mesh_vertadr[mesh]; v < m->mesh_vertadr[mesh] + m->mesh_vertnum[mesh]; ++v) {
      const float* q = m->mesh_vert + 3 * v;
      double w[3];
      for (int i = 0; i < 3; ++i) w[i] = c[i] + R[3 * i] * q[0] + R[3 * i + 1] * q[1] + R[3 * i + 2] * q[2];
      r = std::max(r, OffAxis(w, a, u));
    }
    return p.wheel_geom[side] = g, r;
  }
  f.Add(key, "geom " + geom + " of joint " + joint + " is a " + GeomType(type) +
                 "; a wheel's contact geom is a sphere, a cylinder, a capsule or a mesh");
  return 0;
}

// Axes along the base's y, forward sense, sides, one axle: the wheels' geometry.
void CheckAxes(const Finder& f, const mjData* d, ModelParts& p, double anchor[2][3]) {
  const double* R = d->xmat + 9 * p.base;
  const double* o = d->xpos + 3 * p.base;
  const std::string keys[2] = {"plant.names.wheel_right", "plant.names.wheel_left"};
  for (int side = 0; side < 2; ++side) {
    const int j = p.wheel[side];
    const double w[3] = {d->xanchor[3 * j] - o[0], d->xanchor[3 * j + 1] - o[1], d->xanchor[3 * j + 2] - o[2]};
    double axis[3];
    ToBase(R, w, anchor[side]);
    ToBase(R, d->xaxis + 3 * j, axis);
    const std::string joint = f.Name(mjOBJ_JOINT, j);
    if (std::abs(axis[1]) < 1 - kAxisTol) {
      f.Add(keys[side], "joint " + joint + " turns about " + Vec(axis) + " in the base frame; a driven wheel turns about "
                        "the base's y axis (the base frame is x forward, y left, z up)");
      continue;
    }
    p.forward[side] = axis[1] > 0 ? 1 : -1;
    const int a = p.actuator[side];
    if (a < 0) continue;
    if (p.forward[side] * p.torque_per_ctrl[side] < 0)
      f.Add(keys[side], "a positive torque of actuator " + f.Name(mjOBJ_ACTUATOR, a) + " turns joint " + joint +
                            " backwards (axis " + Vec(axis) + " in the base frame, gear x gain " +
                            Fmt(p.torque_per_ctrl[side]) + "): driving it forward would move the base backward. "
                            "Mirror the axis (y left: 0 1 0) or the gear's sign");
    p.torque_per_ctrl[side] = std::abs(p.torque_per_ctrl[side]);
  }
  if (anchor[0][1] >= anchor[1][1])
    f.Add("plant.names.wheel_right", "joint " + f.Name(mjOBJ_JOINT, p.wheel[0]) + " (y = " + Fmt(anchor[0][1]) +
                                         " m) is not to the right of joint " + f.Name(mjOBJ_JOINT, p.wheel[1]) +
                                         " (y = " + Fmt(anchor[1][1]) + " m) in the base frame (y left): are " +
                                         "plant.names.wheel_right and wheel_left swapped?");
  if (std::abs(anchor[0][0] - anchor[1][0]) > kPosTol || std::abs(anchor[0][2] - anchor[1][2]) > kPosTol)
    f.Add("plant.names.wheel_right", "the wheel joints are not on one axle: " + Vec(anchor[0]) + " and " +
                                         Vec(anchor[1]) + " in the base frame");
}

// The reference point: the named site on the axle midpoint, or the midpoint itself.
void FindReference(const Finder& f, const ModelNames& n, const double anchor[2][3], ModelParts& p) {
  const mjModel* m = f.m;
  double mid[3];
  for (int i = 0; i < 3; ++i) mid[i] = 0.5 * (anchor[0][i] + anchor[1][i]);
  std::copy(mid, mid + 3, p.reference);
  if (!n.reference_site.empty()) {
    const int s = f.Find(mjOBJ_SITE, "site", n.reference_site, "plant.names.reference_site", kEmptySite);
    if (s < 0) return;
    const double* q = m->site_pos + 3 * s;
    if (m->site_bodyid[s] != p.base) {
      f.Add("plant.names.reference_site", "site '" + n.reference_site + "' is on body " +
                                              f.Name(mjOBJ_BODY, m->site_bodyid[s]) + ", not on the base " +
                                              f.Name(mjOBJ_BODY, p.base));
      return;
    }
    if (std::abs(q[0] - mid[0]) > kPosTol || std::abs(q[1] - mid[1]) > kPosTol) {
      f.Add("plant.names.reference_site", "site '" + n.reference_site + "' at " + Vec(q) +
                                              " in the base frame is off the axle midpoint " + Vec(mid) +
                                              ": the reference point of eq. (5) is there (the only point of the "
                                              "chassis that cannot move sideways)");
      return;
    }
    p.site = s;
    std::copy(q, q + 3, p.reference);
  }
  p.reference_at_origin = p.reference[0] == 0 && p.reference[1] == 0 && p.reference[2] == 0;
}

}  // namespace

void ReferencePose(const mjModel* m, mjData* d, const ModelParts& p) {
  std::copy(m->qpos0, m->qpos0 + m->nq, d->qpos);
  if (p.base >= 0) {
    double* q = d->qpos + p.free_qpos + 3;  // level, yaw 0 (as the plant starts it, at the origin)
    q[0] = 1;
    q[1] = q[2] = q[3] = 0;
  }
  mj_kinematics(m, d);
}

void ReferencePoint(const mjModel* m, const mjData* d, const ModelParts& p, double out[3]) {
  if (p.site >= 0) {
    std::copy(d->site_xpos + 3 * p.site, d->site_xpos + 3 * p.site + 3, out);
    return;
  }
  const double* R = d->xmat + 9 * p.base;
  const double* o = d->xpos + 3 * p.base;
  const double* r = p.reference;
  for (int i = 0; i < 3; ++i) out[i] = o[i] + R[3 * i] * r[0] + R[3 * i + 1] * r[1] + R[3 * i + 2] * r[2];
  (void)m;
}

ModelParts FindModelParts(const mjModel* m, const ModelNames& n, const std::string& path,
                          std::vector<ModelProblem>* problems, mjData* scratch) {
  const Finder f{m, path, problems};
  ModelParts p;
  const bool base_ok = FindBase(f, n, p);
  FindWheel(f, 0, n.wheel_right, "plant.names.wheel_right", base_ok, p);
  FindWheel(f, 1, n.wheel_left, "plant.names.wheel_left", base_ok, p);
  if (p.wheel[0] >= 0 && p.wheel[0] == p.wheel[1])
    f.Add("plant.names.wheel_left", "names the same joint as plant.names.wheel_right");
  FindActuator(f, 0, n.actuator_right, "plant.names.actuator_right", "plant.names.wheel_right", p);
  FindActuator(f, 1, n.actuator_left, "plant.names.actuator_left", "plant.names.wheel_left", p);
  if (!base_ok || p.wheel[0] < 0 || p.wheel[1] < 0 || p.wheel[0] == p.wheel[1]) {
    if (!n.reference_site.empty())  // the geometry cannot be checked; the site's existence can
      f.Find(mjOBJ_SITE, "site", n.reference_site, "plant.names.reference_site", kEmptySite);
    return p;
  }
  std::unique_ptr<mjData, void (*)(mjData*)> own(scratch ? nullptr : mj_makeData(m), mj_deleteData);
  mjData* d = scratch ? scratch : own.get();
  ReferencePose(m, d, p);
  double anchor[2][3];
  CheckAxes(f, d, p, anchor);
  const double r[2] = {WheelRadius(f, d, 0, "plant.names.wheel_right", p), WheelRadius(f, d, 1, "plant.names.wheel_left", p)};
  if (p.wheel_geom[0] >= 0 && p.wheel_geom[1] >= 0 && std::abs(r[0] - r[1]) > 1e-9 * std::max(r[0], r[1]))
    f.Add("plant.model", "the wheels differ in radius: " + Fmt(r[0]) + " m (" + f.Name(mjOBJ_JOINT, p.wheel[0]) +
                             ") and " + Fmt(r[1]) + " m (" + f.Name(mjOBJ_JOINT, p.wheel[1]) +
                             "); the analytic model has one wheel radius");
  p.wheel_radius = r[0];
  p.half_track = 0.5 * (anchor[1][1] - anchor[0][1]);
  FindReference(f, n, anchor, p);
  return p;
}

ModelRobot RobotOfModel(const mjModel* m, const mjData* d, const ModelParts& p) {
  ModelRobot out;
  double ref[3];
  ReferencePoint(m, d, p, ref);
  double moment[2] = {0, 0};  // sum of m (x - ref) in world x, y
  for (int b = 1; b < m->nbody; ++b) {
    if (m->body_rootid[b] != m->body_rootid[p.base]) continue;
    const double* R = d->ximat + 9 * b;  // inertial frame -> world, row-major
    const double* I = m->body_inertia + 3 * b;
    const double dx = d->xipos[3 * b] - ref[0], dy = d->xipos[3 * b + 1] - ref[1];
    // world zz element of R diag(I) R^T, plus the parallel-axis term
    out.yaw_inertia += R[6] * R[6] * I[0] + R[7] * R[7] * I[1] + R[8] * R[8] * I[2] + m->body_mass[b] * (dx * dx + dy * dy);
    out.mass += m->body_mass[b];
    moment[0] += m->body_mass[b] * dx;
    moment[1] += m->body_mass[b] * dy;
  }
  const double* R = d->xmat + 9 * p.base;  // the base's x and y axes in world coordinates
  out.com_offset = (R[0] * moment[0] + R[3] * moment[1]) / out.mass;
  out.com_lateral = (R[1] * moment[0] + R[4] * moment[1]) / out.mass;
  return out;
}

std::string ExplainCompileError(const std::string& msg) {
  // MJCF of later MuJoCo versions that 2.2.2's parser rejects (its changelog)
  static const char* later[] = {"implicitfast", "gravcomp", "actuatorfrcrange", "actuatorfrclimited", "actuatorgravcomp",
                                "ls_iterations", "ls_tolerance", "eulerdamp", "frame", "extension", "plugin",
                                "flexcomp", "flex", "replicate", "attach", "dampratio", "jointactuatorfrc", "nativeccd",
                                "multiccd", "orientation", "inheritrange", "sdf", "island"};
  std::string what, element;
  for (const char* lead : {"unrecognized attribute: '", "invalid keyword: '"})
    if (const auto at = msg.find(lead); at != std::string::npos) {
      const auto start = at + std::strlen(lead), end = msg.find('\'', start);
      what = msg.substr(start, end == std::string::npos ? std::string::npos : end - start);
    }
  if (const auto at = msg.find("Element '"); at != std::string::npos) {
    const auto start = at + 9, end = msg.find('\'', start);
    element = msg.substr(start, end == std::string::npos ? std::string::npos : end - start);
  }
  const bool unknown_element = msg.find("unrecognized element") != std::string::npos;
  if (unknown_element) what = element;
  if (what.empty()) return msg;
  const bool known_later = std::find_if(std::begin(later), std::end(later), [&](const char* s) { return what == s; }) !=
                           std::end(later);
  const std::string kind = unknown_element ? "element" : (msg.find("keyword") != std::string::npos ? "value" : "attribute");
  return msg + " -- this MuJoCo is " + mj_versionString() + ", whose MJCF has no " + kind + " '" + what + "'" +
         (known_later ? ": it is a feature of a later MuJoCo, unavailable here (models/README.md lists what 2.2.2 "
                        "lacks); remove it or use what 2.2.2 offers"
                      : " (a later MuJoCo's feature or a misspelling; models/README.md lists what 2.2.2 lacks)");
}

}  // namespace wmr
