#include "video.h"

#include <GL/osmesa.h>
#include <mujoco/mujoco.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <mutex>

#include "mathutil.h"
#include "reference.h"

namespace wmr {

namespace {
// All GL work is serialised: MuJoCo's GL entry points are process-wide, and two threads
// rendering through OSMesa at once crashed in mjr_readPixels (seen with `compare --video-for`).
// Simulation and encoding of parallel runs still overlap.
std::mutex g_gl_mutex;

void DestroyOsMesa(osmesa_context* ctx) {
  std::lock_guard<std::mutex> lock(g_gl_mutex);
  OSMesaDestroyContext(ctx);
}

void FreeScene(mjvScene* scn) {
  mjv_freeScene(scn);
  delete scn;
}

double Now() {
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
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
}  // namespace

// ---------------------------------------------------------------------------------------------

OsMesaContext::OsMesaContext(int width, int height)
    : w_(width), h_(height), colour_(static_cast<std::size_t>(width) * height * 4, 0), ctx_(nullptr, DestroyOsMesa) {
  std::lock_guard<std::mutex> lock(g_gl_mutex);
  ctx_.reset(OSMesaCreateContextExt(OSMESA_RGBA, 24, 8, 0, nullptr));
  if (!ctx_) throw VideoError("video: OSMesa context creation failed");
  if (!OSMesaMakeCurrent(ctx_.get(), colour_.data(), GL_UNSIGNED_BYTE, w_, h_))
    throw VideoError("video: OSMesaMakeCurrent failed");
}

void OsMesaContext::MakeCurrent() { OSMesaMakeCurrent(ctx_.get(), colour_.data(), GL_UNSIGNED_BYTE, w_, h_); }

void OffscreenRenderer::FreeMjrContext::operator()(mjrContext* con) const {
  std::lock_guard<std::mutex> lock(g_gl_mutex);
  gl->MakeCurrent();
  mjr_freeContext(con);
  delete con;
}

OffscreenRenderer::OffscreenRenderer(mjModel* m, const VideoSpec& spec)
    : w_(spec.width),
      h_(spec.height),
      gl_(w_, h_),
      scn_(nullptr, FreeScene),
      con_(nullptr, FreeMjrContext{&gl_}),
      cam_(std::make_unique<mjvCamera>()),
      opt_(std::make_unique<mjvOption>()),
      rgb_(static_cast<std::size_t>(w_) * h_ * 3, 0),
      flipped_(rgb_.size(), 0) {
  std::lock_guard<std::mutex> lock(g_gl_mutex);  // gl_ is still current on this thread
  m->vis.global.offwidth = std::max(m->vis.global.offwidth, w_);
  m->vis.global.offheight = std::max(m->vis.global.offheight, h_);
  m->vis.quality.offsamples = spec.multisample;
  mjv_defaultCamera(cam_.get());
  mjv_defaultOption(opt_.get());
  scn_.reset(new mjvScene());
  mjv_defaultScene(scn_.get());
  mjv_makeScene(m, scn_.get(), 3000);
  con_.reset(new mjrContext());
  mjr_defaultContext(con_.get());
  mjr_makeContext(m, con_.get(), spec.height >= 900 ? mjFONTSCALE_150 : mjFONTSCALE_100);
  mjr_setBuffer(mjFB_OFFSCREEN, con_.get());
  if (con_->currentBuffer != mjFB_OFFSCREEN) throw VideoError("video: offscreen rendering is not active (OSMesa)");
  scn_->flags[mjRND_SHADOW] = spec.shadows;
  scn_->flags[mjRND_REFLECTION] = spec.reflections;
}

OffscreenRenderer::~OffscreenRenderer() = default;

void OffscreenRenderer::Update(const mjModel* m, mjData* d) {
  mjv_updateScene(m, d, opt_.get(), nullptr, cam_.get(), mjCAT_ALL, scn_.get());
}

const unsigned char* OffscreenRenderer::Render(const std::string& labels, const std::string& values) {
  std::lock_guard<std::mutex> lock(g_gl_mutex);
  // the context must be current on the rendering thread (compare renders from worker threads)
  gl_.MakeCurrent();
  mjr_setBuffer(mjFB_OFFSCREEN, con_.get());
  const mjrRect viewport{0, 0, w_, h_};
  mjr_render(viewport, scn_.get(), con_.get());
  mjr_overlay(mjFONT_NORMAL, mjGRID_TOPLEFT, viewport, labels.c_str(), values.c_str(), con_.get());
  mjr_readPixels(rgb_.data(), nullptr, viewport, con_.get());
  const std::size_t row = static_cast<std::size_t>(w_) * 3;
  for (int r = 0; r < h_; ++r)  // OpenGL rows are bottom-up
    std::memcpy(flipped_.data() + r * row, rgb_.data() + (h_ - 1 - r) * row, row);
  return flipped_.data();
}

// ---------------------------------------------------------------------------------------------

GhostTrack GhostTrack::From(const RunResult& r) {
  GhostTrack g;
  g.t = r.Column("t");
  g.x = r.Column("x");
  g.y = r.Column("y");
  g.theta = r.Column("theta");
  return g;
}

VideoRecorder::VideoRecorder(const Scenario& s, MujocoPlant& plant, const std::string& path, GhostTrack ghost,
                             bool progress)
    : s_(s),
      plant_(plant),
      chassis_(mj_name2id(plant.model(), mjOBJ_BODY, "chassis")),
      ghost_(std::move(ghost)),
      progress_(progress) {
  renderer_ = std::make_unique<OffscreenRenderer>(plant.mutable_model(), s.video);
  encoder_ = std::make_unique<VideoEncoder>(path, s.video.width, s.video.height, s.video.fps, s.video.crf);
  total_frames_ = static_cast<long>(std::floor(s.time.duration * s.video.fps + 1e-9)) + 1;
  AimCamera(SampleReferencePath());
  wall_start_ = Now();
}

VideoRecorder::~VideoRecorder() = default;

// The reference path, sampled once; returns the area it and the start cover.
VideoRecorder::Area VideoRecorder::SampleReferencePath() {
  const Reference ref(s_.reference);
  const int n = 400;
  Area a{1e9, -1e9, 1e9, -1e9};
  for (int i = 0; i <= n; ++i) {
    const RefSample r = ref.Sample(s_.time.duration * i / n);
    ref_path_.push_back({r.x, r.y});
    a.xmin = std::min(a.xmin, r.x);
    a.xmax = std::max(a.xmax, r.x);
    a.ymin = std::min(a.ymin, r.y);
    a.ymax = std::max(a.ymax, r.y);
  }
  a.xmin = std::min(a.xmin, s_.initial.x);
  a.xmax = std::max(a.xmax, s_.initial.x);
  a.ymin = std::min(a.ymin, s_.initial.y);
  a.ymax = std::max(a.ymax, s_.initial.y);
  return a;
}

// overview: the whole area from above at an angle; follow: a camera tracking the chassis
void VideoRecorder::AimCamera(const Area& a) {
  const mjModel* m = plant_.model();
  mjvCamera& cam = renderer_->camera();
  if (s_.video.camera == "overview") {
    cam.type = mjCAMERA_FREE;
    cam.lookat[0] = 0.5 * (a.xmin + a.xmax);
    cam.lookat[1] = 0.5 * (a.ymin + a.ymax);
    cam.lookat[2] = 0;
    const double extent = std::max({a.xmax - a.xmin, (a.ymax - a.ymin) * s_.video.width / s_.video.height, 1.0});
    cam.distance = 0.75 * extent / std::tan(0.5 * m->vis.global.fovy * kPi / 180.0) + 0.5;
    cam.elevation = -60;
    cam.azimuth = 90;
  } else {
    cam.type = mjCAMERA_TRACKING;
    cam.trackbodyid = chassis_;
    // the tracking camera eases its look-at point towards the body: start it there
    cam.lookat[0] = s_.initial.x;
    cam.lookat[1] = s_.initial.y;
    cam.lookat[2] = m->body_pos[3 * cam.trackbodyid + 2];
    cam.distance = 2.2;
    cam.elevation = -32;
    cam.azimuth = 135;
  }
}

void VideoRecorder::OnStep(const StepInfo& info) {
  if (!error_.empty() || !encoder_) return;
  try {
    while (next_frame_ < total_frames_ && info.t + 1e-9 >= next_frame_ / s_.video.fps) {
      Frame(info);
      ++next_frame_;
    }
  } catch (const std::exception& e) {
    error_ = e.what();
    encoder_.reset();  // abandons the partial file
  }
}

void VideoRecorder::Frame(const StepInfo& info) {
  renderer_->Update(plant_.model(), plant_.mutable_data());
  mjvScene& scn = renderer_->scene();
  AddPathAndTrail(scn, info);
  if (s_.video.ghost && !ghost_.empty()) {
    const Pose ghost = GhostPose(info.t);
    if (s_.video.trail) {
      static const float kGhostTrail[4] = {0.2f, 0.45f, 0.95f, 0.6f};
      ghost_trail_.push_back({ghost.x, ghost.y});
      Polyline(scn, ghost_trail_, kGhostTrail, 2.0, 0.005, 200);
    }
    AddGhost(scn, ghost);
  }
  AddDisturbanceArrow(scn, info);
  const unsigned char* frame =
      renderer_->Render("t\ncontrol\nplant\ne_x, e_y\ne_theta\ndisturb.", OverlayValues(info));
  encoder_->Write(frame);
  if (progress_) ReportProgress();
}

// GL lines (width in pixels): capsules cost ~10x more per frame on a software renderer
void VideoRecorder::AddPathAndTrail(mjvScene& scn, const StepInfo& info) {
  static const float kRef[4] = {0.1f, 0.1f, 0.1f, 1.0f};
  static const float kTrail[4] = {0.95f, 0.45f, 0.05f, 1.0f};
  if (s_.video.path) Polyline(scn, ref_path_, kRef, 2.0, 0.003, 200);
  if (s_.video.trail) {
    trail_.push_back({info.state.x, info.state.y});
    Polyline(scn, trail_, kTrail, 3.0, 0.004, 200);
  }
}

// The analytic run's pose at t, linearly interpolated between its log samples.
VideoRecorder::Pose VideoRecorder::GhostPose(double t) const {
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

// The robot's own scene geoms (every body but the world's) moved to the ghost's pose, translucent.
void VideoRecorder::AddGhost(mjvScene& scn, const Pose& ghost) {
  const mjModel* m = plant_.model();
  const mjData* d = plant_.data();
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
    g->rgba[0] = 0.55f * g->rgba[0] + 0.45f * 0.3f;
    g->rgba[1] = 0.55f * g->rgba[1] + 0.45f * 0.55f;
    g->rgba[2] = 0.55f * g->rgba[2] + 0.45f * 1.0f;
    g->rgba[3] = 0.35f;
    g->transparent = 1;
  }
}

// The disturbance force as an arrow above the chassis, 0.4 m per m/s^2, while it acts.
void VideoRecorder::AddDisturbanceArrow(mjvScene& scn, const StepInfo& info) {
  static const float kArrow[4] = {0.9f, 0.1f, 0.1f, 1.0f};
  const Vec3& dist = info.disturbance;
  if (!(std::hypot(dist[0], dist[1]) > 1e-9)) return;
  mjvGeom* g = AddGeom(scn);
  if (!g) return;
  std::copy(kArrow, kArrow + 4, g->rgba);
  const double z = 0.32;
  mjv_makeConnector(g, mjGEOM_ARROW, 0.035, info.state.x, info.state.y, z, info.state.x + 0.4 * dist[0],
                    info.state.y + 0.4 * dist[1], z);
}

// The right column of the overlay (labels in Frame).
std::string VideoRecorder::OverlayValues(const StepInfo& info) const {
  const Vec3& dist = info.disturbance;
  const bool disturbed = std::hypot(dist[0], dist[1]) > 1e-9 || dist[2] != 0;
  char values[512];
  std::snprintf(values, sizeof values, "%.2f s\n%s\n%s\n%+.3f  %+.3f m\n%+.3f rad\n%s", info.t,
                s_.controller.c_str(), s_.video.ghost && !ghost_.empty() ? "mujoco + analytic ghost" : "mujoco",
                info.error[0], info.error[1], info.error[2], disturbed ? "ON (red arrow)" : "off");
  return values;
}

// After two seconds of wall time, on stderr.
void VideoRecorder::ReportProgress() const {
  if (Now() - wall_start_ <= 2.0) return;
  std::fprintf(stderr, "\rvideo: %3ld%% (%ld/%ld frames)", 100 * (next_frame_ + 1) / total_frames_, next_frame_ + 1,
               total_frames_);
  if (next_frame_ + 1 == total_frames_) std::fprintf(stderr, "\n");
}

void VideoRecorder::Finish() {
  if (!error_.empty()) throw VideoError(error_);
  if (!encoder_) throw VideoError("video: nothing recorded");
  encoder_->Finish();
}

}  // namespace wmr
