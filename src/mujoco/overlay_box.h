// An opaque box behind mjr_overlay's two columns at the top left, so that nothing of the scene
// (the path, the trails) shows through the text: MuJoCo blends its overlay background at 50 %.
// The box is sized as mjr_overlay (MuJoCo 2.2) lays its columns out: 5 px margins and line gaps,
// each column its longest line plus 13 px wide. For the renderer libraries (GL), header only.
#pragma once

#include <mujoco/mujoco.h>

#include <algorithm>

namespace wmr {

// Width and height [px] of one column of overlay text.
inline void OverlayColumnSize(const mjrContext& con, const char* text, int& w, int& h) {
  const int pad = 5;
  int line = 0, widest = 0, rows = 1;
  for (const char* c = text; *c; ++c) {
    if (*c == '\n') {
      ++rows;
      line = 0;
    } else {
      widest = std::max(widest, line += con.charWidth[std::min<unsigned char>(static_cast<unsigned char>(*c), 126)]);
    }
  }
  w = pad + widest + 8;
  h = pad + rows * con.charHeight + (rows - 1) * pad;
}

// Draws the box for mjr_overlay(mjFONT_NORMAL, mjGRID_TOPLEFT, vp, labels, values, &con).
inline void OverlayBackground(const mjrContext& con, const mjrRect& vp, const char* labels, const char* values) {
  int w1, h1, w2, h2;
  OverlayColumnSize(con, labels, w1, h1);
  OverlayColumnSize(con, values, w2, h2);
  const int pad = 5, w = (w1 - 2) + pad + w2, h = std::max(h1, h2);
  mjr_rectangle({vp.left + pad, vp.bottom + vp.height - 1 - pad - h, w, h}, 0.2f, 0.2f, 0.2f, 1.0f);
}

}  // namespace wmr
