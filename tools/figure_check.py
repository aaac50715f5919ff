"""Defects a reader of a figure would send back, found on the rendered figure:

- an empty panel (no data drawn inside its limits);
- a line drawn as a solid block (a chatter or near-constant signal stretched by autoscaling):
  its colour covers more than BLOCK of the panel;
- a legend over data (any data point or bar inside a legend's box), or a legend cut off by the
  figure's edge;
- an inset hiding more than INSET_HIDES of its panel's data points.

    import figure_check; problems = figure_check.check(fig)     # [] when clean

tools/plot_style.save() runs it on every figure it writes.
"""
import numpy as np

BLOCK = 0.2
INSET_HIDES = 0.01
COLOUR_TOL = 40  # RGB distance: anti-aliased edges of a line stay within it of the line's colour


def _axes(fig):
    out = []
    for ax in fig.axes:
        if ax.get_visible():
            out.append(ax)
            out += [c for c in ax.child_axes if c.get_visible()]
    return out


def _name(ax):
    t = ax.get_title() or ax.get_ylabel() or ax.get_xlabel() or "inset"
    return f"panel '{t}'"


def _data_lines(ax):
    return [ln for ln in ax.get_lines() if ln.get_visible() and ln.get_transform() == ax.transData]


def _line_points(ax, ln, dense=4000):
    """The line's points in display pixels, densified along its segments, clipped to the panel."""
    xy = np.asarray(ln.get_xydata(), float)
    xy = xy[np.all(np.isfinite(xy), axis=1)]
    if len(xy) == 0:
        return np.zeros((0, 2))
    p = ax.transData.transform(xy)
    if 1 < len(p) < dense:
        s = np.linspace(0, len(p) - 1, dense)
        i = np.minimum(s.astype(int), len(p) - 2)
        f = (s - i)[:, None]
        p = p[i] * (1 - f) + p[i + 1] * f
    bb = ax.bbox
    keep = (p[:, 0] >= bb.x0) & (p[:, 0] <= bb.x1) & (p[:, 1] >= bb.y0) & (p[:, 1] <= bb.y1)
    return p[keep]


def _bars(ax):
    from matplotlib.patches import Rectangle
    return [p.get_window_extent() for p in ax.patches
            if isinstance(p, Rectangle) and p.get_visible() and p.get_data_transform() == ax.transData
            and p.get_width() * p.get_height() != 0]


def _collections(ax):
    return [c for c in ax.collections if c.get_visible() and len(c.get_offsets()) + len(c.get_paths()) > 0]


def _empty(ax):
    if any(len(_line_points(ax, ln, dense=0)) for ln in _data_lines(ax)):
        return False
    return not (_bars(ax) or _collections(ax) or [p for p in ax.patches if p.get_data_transform() == ax.transData])


def _blocks(ax, img):
    """Lines whose colour covers more than BLOCK of the panel's pixels."""
    from matplotlib.colors import to_rgb
    h = img.shape[0]
    bb = ax.bbox
    r0, r1 = int(max(h - bb.y1, 0)) + 2, int(min(h - bb.y0, h)) - 2
    c0, c1 = int(max(bb.x0, 0)) + 2, int(min(bb.x1, img.shape[1])) - 2
    crop = img[r0:r1, c0:c1].astype(float)
    if crop.size == 0:
        return []
    out, seen = [], set()
    for ln in _data_lines(ax):
        if len(ln.get_xydata()) < 40:
            continue
        rgb = tuple(round(255 * v) for v in to_rgb(ln.get_color()))
        if rgb in seen:
            continue
        seen.add(rgb)
        frac = float((np.linalg.norm(crop - rgb, axis=2) < COLOUR_TOL).mean())
        if frac > BLOCK:
            out.append(f"{_name(ax)}: line '{ln.get_label()}' covers {100 * frac:.0f} % of the panel "
                       "(a chatter or constant drawn as a block)")
    return out


def _legend_overlaps(fig, leg, axes):
    lb = leg.get_window_extent()
    out = []
    if lb.x0 < fig.bbox.x0 - 1 or lb.y0 < fig.bbox.y0 - 1 or lb.x1 > fig.bbox.x1 + 1 or lb.y1 > fig.bbox.y1 + 1:
        out.append("a legend is cut off by the figure's edge")
    for ax in axes:
        for ln in _data_lines(ax):
            p = _line_points(ax, ln)
            if ((p[:, 0] > lb.x0) & (p[:, 0] < lb.x1) & (p[:, 1] > lb.y0) & (p[:, 1] < lb.y1)).any():
                out.append(f"the legend covers line '{ln.get_label()}' in {_name(ax)}")
        if any(b.overlaps(lb) for b in _bars(ax)):
            out.append(f"the legend covers bars in {_name(ax)}")
    return out


def _inset_hides(ax):
    out = []
    for ins in ax.child_axes:
        ib = ins.get_window_extent()
        pts = [_line_points(ax, ln, dense=0) for ln in _data_lines(ax)]
        pts = np.concatenate(pts) if pts else np.zeros((0, 2))
        if len(pts):
            frac = float(((pts[:, 0] > ib.x0) & (pts[:, 0] < ib.x1) & (pts[:, 1] > ib.y0) & (pts[:, 1] < ib.y1)).mean())
            if frac > INSET_HIDES:
                out.append(f"{_name(ax)}: its inset hides {100 * frac:.1f} % of the data")
    return out


def check(fig):
    """Every defect found, as sentences; [] for a clean figure."""
    fig.canvas.draw()
    img = np.asarray(fig.canvas.buffer_rgba())[..., :3]
    axes = _axes(fig)
    out = []
    for ax in axes:
        if _empty(ax):
            out.append(f"{_name(ax)} is empty")
            continue
        out += _blocks(ax, img)
        out += _inset_hides(ax)
    legends = [ax.get_legend() for ax in axes if ax.get_legend()] + list(fig.legends)
    for leg in legends:
        out += _legend_overlaps(fig, leg, axes)
    return out
