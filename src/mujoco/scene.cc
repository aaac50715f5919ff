#include "scene.h"

#include <mujoco/mujoco.h>

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "mathutil.h"
#include "reference.h"

namespace wmr {

namespace {
void FreeScene(mjvScene* scn) {
  mjv_freeScene(scn);
  delete scn;
}

// Adds one decor geom to the scene if there is room.
mjvGeom* AddGeom(mjvScene& scn) {
  if (scn.ngeom >= scn.maxgeom) return nullptr;
  mjvGeom* g = scn.geoms + scn.ngeom++;
  mjv_initGeom(g, mjGEOM_NONE, nullptr, nullptr, nullptr, nullptr);
  g->objtype = mjOBJ_UNKNOWN;
  g->objid = -1;
  g->category = mjCAT_DECOR;
  g->segid = -1;
  return g;
}

void Segment(mjvScene& scn, const float rgba[4], double width, const std::array<double, 2>& a,
             const std::array<double, 2>& b, double z) {
  mjvGeom* g = AddGeom(scn);
  if (!g) return;
  std::copy(rgba, rgba + 4, g->rgba);
  mjv_makeConnector(g, mjGEOM_LINE, width, a[0], a[1], z, b[0], b[1], z);
}

// Draws a polyline with at most `max_segments` segments.
void Polyline(mjvScene& scn, const std::vector<std::array<double, 2>>& pts, const float rgba[4], double width,
              double z, std::size_t max_segments) {
  if (pts.size() < 2) return;
  const std::size_t stride = std::max<std::size_t>(1, (pts.size() - 1 + max_segments - 1) / max_segments);
  std::size_t i = 0;
  for (; i + stride < pts.size(); i += stride) Segment(scn, rgba, width, pts[i], pts[i + stride], z);
  if (i + 1 < pts.size()) Segment(scn, rgba, width, pts[i], pts.back(), z);
}

// Places g, a copy of geom src of the robot at chassis pose (pc, Rc), at the same pose relative
// to a chassis at (pg, Rg).
void MoveToGhost(const mjvGeom& src, const double pc[3], const double Rc[9], const double pg[3], const double Rg[9],
                 mjvGeom* g) {
  double rel[3], relR[9];  // pose in the chassis frame
  for (int r = 0; r < 3; ++r) {
    rel[r] = 0;
    for (int q = 0; q < 3; ++q) rel[r] += Rc[3 * q + r] * (src.pos[q] - pc[q]);
  }
  for (int r = 0; r < 3; ++r)
    for (int col = 0; col < 3; ++col) {
      relR[3 * r + col] = 0;
      for (int q = 0; q < 3; ++q) relR[3 * r + col] += Rc[3 * q + r] * src.mat[3 * q + col];
    }
  for (int r = 0; r < 3; ++r) {
    double p = pg[r];
    for (int q = 0; q < 3; ++q) p += Rg[3 * r + q] * rel[q];
    g->pos[r] = static_cast<float>(p);
    for (int col = 0; col < 3; ++col) {
      double v = 0;
      for (int q = 0; q < 3; ++q) v += Rg[3 * r + q] * relR[3 * q + col];
      g->mat[3 * r + col] = static_cast<float>(v);
    }
  }
}

bool Disturbed(const Vec3& d) { return std::hypot(d[0], d[1]) > 1e-9; }
}  // namespace

GhostTrack GhostTrack::From(const RunResult& r) {
  GhostTrack g;
  g.t = r.Column("t");
  g.x = r.Column("x");
  g.y = r.Column("y");
  g.theta = r.Column("theta");
  return g;
}

SceneSample SceneSample::From(const StepInfo& info) {
  return SceneSample{info.t, info.state.x, info.state.y, info.error, info.disturbance};
}

RunScene::RunScene(const Scenario& s, const mjModel* m, GhostTrack ghost)
    : s_(s),
      m_(m),
      chassis_(mj_name2id(m, mjOBJ_BODY, s.plant.names.base.c_str())),
      ghost_(std::move(ghost)),
      scn_(nullptr, FreeScene),
      cam_(std::make_unique<mjvCamera>()),
      opt_(std::make_unique<mjvOption>()) {
  toggles_.path = s.video.path;
  toggles_.trail = s.video.trail;
  toggles_.ghost = s.video.ghost;
  toggles_.marker = s.video.marker;
  mjv_defaultCamera(cam_.get());
  mjv_defaultOption(opt_.get());
  scn_.reset(new mjvScene());
  mjv_defaultScene(scn_.get());
  mjv_makeScene(m, scn_.get(), 3000);
  scn_->flags[mjRND_SHADOW] = s.video.shadows;
  scn_->flags[mjRND_REFLECTION] = s.video.reflections;
  SampleReferencePath();
  AimCamera(s.video.camera);
}

RunScene::~RunScene() = default;

// The reference path, sampled once, and the area it and the start cover.
void RunScene::SampleReferencePath() {
  const Reference ref(s_.reference);
  const int n = 400;
  for (int i = 0; i <= n; ++i) {
    const RefSample r = ref.Sample(s_.time.duration * i / n);
    ref_path_.push_back({r.x, r.y});
    xmin_ = std::min(xmin_, r.x);
    xmax_ = std::max(xmax_, r.x);
    ymin_ = std::min(ymin_, r.y);
    ymax_ = std::max(ymax_, r.y);
  }
  xmin_ = std::min(xmin_, s_.initial.x);
  xmax_ = std::max(xmax_, s_.initial.x);
  ymin_ = std::min(ymin_, s_.initial.y);
  ymax_ = std::max(ymax_, s_.initial.y);
}

// overview: the whole area from above at an angle; top: straight down; follow: tracking the chassis
void RunScene::AimCamera(const std::string& mode) {
  mjvCamera& cam = *cam_;
  if (mode == "overview" || mode == "top") {
    cam.type = mjCAMERA_FREE;
    cam.lookat[0] = 0.5 * (xmin_ + xmax_);
    cam.lookat[1] = 0.5 * (ymin_ + ymax_);
    cam.lookat[2] = 0;
    const double extent = std::max({xmax_ - xmin_, (ymax_ - ymin_) * s_.video.width / s_.video.height, 1.0});
    cam.distance = 0.75 * extent / std::tan(0.5 * m_->vis.global.fovy * kPi / 180.0) + 0.5;
    cam.elevation = mode == "top" ? -90 : -60;
    cam.azimuth = 90;
  } else {
    cam.type = mjCAMERA_TRACKING;
    cam.trackbodyid = chassis_;
    // the tracking camera eases its look-at point towards the body: start it there
    cam.lookat[0] = s_.initial.x;
    cam.lookat[1] = s_.initial.y;
    cam.lookat[2] = m_->body_pos[3 * cam.trackbodyid + 2];
    cam.distance = 2.2;
    cam.elevation = -32;
    cam.azimuth = 135;
  }
}

void RunScene::ExtendTrail(const SceneSample& at) {
  trail_t_.push_back(at.t);
  trail_.push_back({at.x, at.y});
  if (!ghost_.empty()) {
    const Pose ghost = GhostPose(at.t);
    ghost_trail_.push_back({ghost.x, ghost.y});
  }
}

void RunScene::CutTrail(double t) {
  while (!trail_t_.empty() && trail_t_.back() > t) {
    trail_t_.pop_back();
    trail_.pop_back();
    if (!ghost_trail_.empty()) ghost_trail_.pop_back();
  }
}

void RunScene::Build(const mjModel* m, mjData* d, const SceneSample& at, bool extend) {
  if (extend) ExtendTrail(at);
  mjv_updateScene(m, d, opt_.get(), nullptr, cam_.get(), mjCAT_ALL, scn_.get());
  AddPathAndTrail();
  if (toggles_.marker) AddReferenceMarker(at);
  if (!ghost_.empty()) {
    static const float kGhostTrail[4] = {0.2f, 0.45f, 0.95f, 0.6f};
    if (toggles_.ghost && toggles_.trail) Polyline(*scn_, ghost_trail_, kGhostTrail, 2.0, 0.005, 200);
    if (toggles_.ghost) AddGhost(m, d, GhostPose(at.t));
  }
  if (toggles_.arrow) AddDisturbanceArrow(at);
}

// GL lines (width in pixels): capsules cost ~10x more per frame on a software renderer
void RunScene::AddPathAndTrail() {
  static const float kRef[4] = {0.1f, 0.1f, 0.1f, 1.0f};
  static const float kTrail[4] = {0.95f, 0.45f, 0.05f, 1.0f};
  if (toggles_.path) Polyline(*scn_, ref_path_, kRef, 2.0, 0.003, 200);
  if (toggles_.trail) Polyline(*scn_, trail_, kTrail, 3.0, 0.004, 200);
}

// The reference point at t (the robot's position minus its error): a black pole reaching above the
// chassis with a ball on top, so that an offset of a few centimetres shows even from above.
void RunScene::AddReferenceMarker(const SceneSample& at) {
  static const float kMarker[4] = {0.05f, 0.05f, 0.05f, 1.0f};
  const double x = at.x - at.error[0], y = at.y - at.error[1], top = 0.36;
  if (mjvGeom* pole = AddGeom(*scn_)) {
    std::copy(kMarker, kMarker + 4, pole->rgba);
    mjv_makeConnector(pole, mjGEOM_CYLINDER, 0.006, x, y, 0.0, x, y, top);
  }
  if (mjvGeom* ball = AddGeom(*scn_)) {
    ball->type = mjGEOM_SPHERE;
    std::fill(ball->size, ball->size + 3, 0.025f);
    ball->pos[0] = static_cast<float>(x);
    ball->pos[1] = static_cast<float>(y);
    ball->pos[2] = static_cast<float>(top);
    std::copy(kMarker, kMarker + 4, ball->rgba);
  }
}

// The analytic run's pose at t, linearly interpolated between its log samples.
RunScene::Pose RunScene::GhostPose(double t) const {
  const auto it = std::lower_bound(ghost_.t.begin(), ghost_.t.end(), t);
  const std::size_t k = std::min<std::size_t>(it - ghost_.t.begin(), ghost_.t.size() - 1);
  Pose p{ghost_.x[k], ghost_.y[k], ghost_.theta[k]};
  if (k > 0 && ghost_.t[k] > t) {
    const double a = (t - ghost_.t[k - 1]) / (ghost_.t[k] - ghost_.t[k - 1]);
    p.x = ghost_.x[k - 1] + a * (p.x - ghost_.x[k - 1]);
    p.y = ghost_.y[k - 1] + a * (p.y - ghost_.y[k - 1]);
    p.theta = ghost_.theta[k - 1] + a * (p.theta - ghost_.theta[k - 1]);
  }
  return p;
}

// The robot's own scene geoms (every body but the world's) moved to the ghost's pose, translucent
// and 8 % larger: where the two robots coincide the ghost shows as a blue shell around the other.
void RunScene::AddGhost(const mjModel* m, const mjData* d, const Pose& ghost) {
  mjvScene& scn = *scn_;
  const double* pc = d->xpos + 3 * chassis_;
  const double* Rc = d->xmat + 9 * chassis_;
  const double c = std::cos(ghost.theta), sn = std::sin(ghost.theta);
  const double Rg[9] = {c, -sn, 0, sn, c, 0, 0, 0, 1};
  const double pg[3] = {ghost.x, ghost.y, pc[2]};  // level, at the chassis' height
  const int n0 = scn.ngeom;
  for (int i = 0; i < n0; ++i) {
    const mjvGeom src = scn.geoms[i];
    if (src.objtype != mjOBJ_GEOM || src.objid < 0 || m->geom_bodyid[src.objid] == 0) continue;
    mjvGeom* g = AddGeom(scn);
    if (!g) break;
    *g = src;
    g->objtype = mjOBJ_UNKNOWN;
    g->objid = -1;
    g->category = mjCAT_DECOR;
    g->segid = -1;
    MoveToGhost(src, pc, Rc, pg, Rg, g);
    for (float& v : g->size) v *= 1.08f;
    g->rgba[0] = 0.55f * g->rgba[0] + 0.45f * 0.3f;
    g->rgba[1] = 0.55f * g->rgba[1] + 0.45f * 0.55f;
    g->rgba[2] = 0.55f * g->rgba[2] + 0.45f * 1.0f;
    g->rgba[3] = 0.35f;
    g->transparent = 1;
  }
}

// The disturbance force as an arrow above the chassis, 0.4 m per m/s^2, while it acts.
void RunScene::AddDisturbanceArrow(const SceneSample& at) {
  static const float kArrow[4] = {0.9f, 0.1f, 0.1f, 1.0f};
  const Vec3& dist = at.disturbance;
  if (!Disturbed(dist)) return;
  mjvGeom* g = AddGeom(*scn_);
  if (!g) return;
  std::copy(kArrow, kArrow + 4, g->rgba);
  const double z = 0.32;
  mjv_makeConnector(g, mjGEOM_ARROW, 0.035, at.x, at.y, z, at.x + 0.4 * dist[0], at.y + 0.4 * dist[1], z);
}

const char* RunScene::OverlayLabels() { return "t\ncontrol\nplant\ne_x, e_y\ne_theta\ndisturb."; }

std::string RunScene::OverlayValues(const SceneSample& at) const {
  const Vec3& dist = at.disturbance;
  const bool disturbed = Disturbed(dist) || dist[2] != 0;
  char values[512];
  std::snprintf(values, sizeof values, "%.2f s\n%s\n%s\n%+.3f  %+.3f m\n%+.3f rad\n%s", at.t, s_.controller.c_str(),
                toggles_.ghost && !ghost_.empty() ? "mujoco + analytic ghost" : "mujoco", at.error[0], at.error[1],
                at.error[2], disturbed ? "ON (red arrow)" : "off");
  return values;
}

ShownPose::ShownPose(const mjModel* m) : m_(m), d_(mj_makeData(m), mj_deleteData) {}

ShownPose::~ShownPose() = default;

void ShownPose::BuildInitial(RunScene& scene) {
  mj_kinematics(m_, d_.get());
  scene.Build(m_, d_.get(), SceneSample{}, false);
}

void ShownPose::Build(RunScene& scene, const std::vector<double>& qpos, const SceneSample& at) {
  std::copy(qpos.begin(), qpos.end(), d_->qpos);
  mj_kinematics(m_, d_.get());
  mj_comPos(m_, d_.get());
  mj_camlight(m_, d_.get());
  mjvCamera& cam = scene.camera();
  if (cam.type == mjCAMERA_TRACKING)
    std::copy(d_->subtree_com + 3 * cam.trackbodyid, d_->subtree_com + 3 * cam.trackbodyid + 3, cam.lookat);
  scene.Build(m_, d_.get(), at, false);
}

}  // namespace wmr
