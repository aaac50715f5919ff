"""Defects a reader of a figure would send back, found on the rendered figure:

- an empty panel (no data drawn inside its limits);
- a line drawn as a solid block (a chatter or near-constant signal stretched by autoscaling):
  its colour covers more than BLOCK of the panel;
- a legend over data (any data point or bar inside a legend's box), or a legend cut off by the
  figure's edge;
- an inset hiding more than INSET_HIDES of its panel's data points;
- a figure wider than MAX_WIDTH inches (a two-column page is 7.16 in);
- text smaller than MIN_PT points at the final size (a figure wider than the page is scaled
  down to 7.16 in, and its text with it);
- text running into other text (closer than GAP_PT): tick labels into each other (rotated labels by their rotated
  outline), into axis labels or titles, and text under a legend or an inset; text cut off by
  the figure's edge;
- a legend entry whose swatch differs from its curve (colour, dash pattern, marker), or that
  matches no curve, bar or band of the figure;
- a path (a panel of equal aspect, x against y) that leaves its panel: a trajectory cut off.

    import figure_check; problems = figure_check.check(fig)     # [] when clean
    figure_check.check(fig, min_pt=7)                            # a stricter text size

tools/plot_style.save() runs it on every figure it writes.
"""
import copy
import math
import re
import zlib

import numpy as np

BLOCK = 0.2
INSET_HIDES = 0.01
COLOUR_TOL = 40  # RGB distance: anti-aliased edges of a line stay within it of the line's colour
MAX_WIDTH = 7.2  # in
PAGE_WIDTH = 7.16  # in: what a wider figure is scaled down to
MIN_PT = 6.0
GAP_PT = 1.0  # text closer than this to other text reads as one run ("0.00000.0025")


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


def _clipped_paths(ax):
    """A path panel (equal aspect: x against y) whose line leaves its limits: a trajectory cut off.
    Time panels may clip an outlier on purpose (robust limits), a zoom inset clips by design."""
    if ax.get_aspect() not in (1.0, "equal"):
        return []
    (x0, x1), (y0, y1) = sorted(ax.get_xlim()), sorted(ax.get_ylim())
    tol_x, tol_y = 1e-6 * (x1 - x0), 1e-6 * (y1 - y0)
    out = []
    for ln in _data_lines(ax):
        xy = np.asarray(ln.get_xydata(), float)
        xy = xy[np.all(np.isfinite(xy), axis=1)]
        if len(xy) and (xy[:, 0].min() < x0 - tol_x or xy[:, 0].max() > x1 + tol_x or
                        xy[:, 1].min() < y0 - tol_y or xy[:, 1].max() > y1 + tol_y):
            out.append(f"{_name(ax)}: the path of '{ln.get_label()}' leaves the panel (cut off at its limits)")
    return out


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


def _too_wide(fig):
    w = fig.get_figwidth()
    return [f"the figure is {w:.2f} in wide (at most {MAX_WIDTH} in: one column 3.5 in, two columns 7.16 in)"] \
        if w > MAX_WIDTH + 1e-6 else []


def _tick_labels(ax, axis, horizontal):
    """The tick labels the axis draws: visible, not empty, inside the panel along the axis."""
    bb = ax.bbox
    out = []
    for t in axis.get_ticklabels(minor=False) + axis.get_ticklabels(minor=True):
        if not (t.get_visible() and t.get_text().strip()):
            continue
        e = t.get_window_extent()
        c = 0.5 * (e.x0 + e.x1) if horizontal else 0.5 * (e.y0 + e.y1)
        lo, hi = (bb.x0, bb.x1) if horizontal else (bb.y0, bb.y1)
        if lo - 1 <= c <= hi + 1:
            out.append(t)
    return out


def _texts(fig):
    """[(text artist, what it is, owner)] of every text drawn, legends' entries excepted."""
    out = []
    for ax in _axes(fig):
        for axis, horizontal, which in ((ax.xaxis, True, "x"), (ax.yaxis, False, "y")):
            out += [(t, f"{which} tick label", ax) for t in _tick_labels(ax, axis, horizontal)]
            out += [(t, f"{which} axis label", ax) for t in (axis.label, axis.get_offset_text())]
        titles = [ax.title] + [getattr(ax, a) for a in ("_left_title", "_right_title") if hasattr(ax, a)]
        out += [(t, "title", ax) for t in titles] + [(t, "text", ax) for t in ax.texts]
    sup = [getattr(fig, a, None) for a in ("_suptitle", "_supxlabel", "_supylabel")]
    out += [(t, "figure title", fig) for t in sup if t is not None] + [(t, "text", fig) for t in fig.texts]
    seen = set()  # the suptitle is among fig.texts too
    return [(t, kind, o) for t, kind, o in out
            if t.get_visible() and t.get_text().strip() and not (id(t) in seen or seen.add(id(t)))]


def _legend_texts(fig):
    return [t for ax in _axes(fig) if ax.get_legend() for t in ax.get_legend().get_texts()] + \
        [t for leg in fig.legends for t in leg.get_texts()]


def _small_text(fig, min_pt):
    """Text below min_pt at the final size, one sentence per size found."""
    scale = min(1.0, PAGE_WIDTH / fig.get_figwidth())
    small = {}
    for t in [t for t, _, _ in _texts(fig)] + _legend_texts(fig):
        if t.get_visible() and t.get_text().strip():
            pt = t.get_fontsize() * scale
            if pt < min_pt - 1e-6:
                small.setdefault(round(pt, 1), []).append(t.get_text())
    return [f"{len(v)} text(s) of {pt:g} pt at the final size (at least {min_pt:g}), e.g. '{v[0]}'"
            for pt, v in sorted(small.items())]


def _cut_off(fig, r):
    """Text reaching past the figure's edge."""
    w, h = fig.bbox.width, fig.bbox.height
    out = []
    for t, kind, _ in _texts(fig):
        p = _outline(t, r)
        if p[:, 0].min() < -1 or p[:, 1].min() < -1 or p[:, 0].max() > w + 1 or p[:, 1].max() > h + 1:
            out.append(f"{kind} '{t.get_text()}' is cut off by the figure's edge")
    return out


def _outline(t, r):
    """The text's outline in display pixels: 4 corners, rotated with the text."""
    e = t.get_window_extent(r)
    a = np.deg2rad(t.get_rotation())
    if abs(np.sin(a)) < 1e-9 or abs(np.cos(a)) < 1e-9:
        return _box_corners(e)
    flat = copy.copy(t)
    flat.set_rotation(0)
    f = flat.get_window_extent(r)
    c, s = np.cos(a), np.sin(a)
    half = np.array([[-1, -1], [1, -1], [1, 1], [-1, 1]]) * [f.width / 2, f.height / 2]
    return np.array([[e.x0 + e.x1, e.y0 + e.y1]]) / 2 + half @ np.array([[c, s], [-s, c]])


def _box_corners(b):
    return np.array([[b.x0, b.y0], [b.x1, b.y0], [b.x1, b.y1], [b.x0, b.y1]], float)


def _overlap(p, q, gap):
    """Two convex outlines closer than gap pixels (separating axes)."""
    for poly in (p, q):
        for k in range(4):
            edge = poly[(k + 1) % 4] - poly[k]
            n = np.array([-edge[1], edge[0]])
            if not n.any():
                continue
            n = n / np.linalg.norm(n)
            a, b = p @ n, q @ n
            if a.max() + gap <= b.min() or b.max() + gap <= a.min():
                return False
    return True


def texts_overlap(a, b, r):
    """Two drawn texts closer than GAP_PT (r: the figure's renderer)."""
    return _overlap(_outline(a, r), _outline(b, r), GAP_PT * a.figure.dpi / 72)


def _overlapping_text(fig, r, limit=6):
    """Text that runs into other text, into a legend or under an inset."""
    items = [(f"{kind} '{t.get_text()}'", _outline(t, r), o) for t, kind, o in _texts(fig)]
    items += [("a legend", _box_corners(leg.get_window_extent(r)), leg)
              for leg in fig.legends + [ax.get_legend() for ax in _axes(fig) if ax.get_legend()]]
    items += [(f"the inset of {_name(ax)}", _box_corners(ins.get_window_extent(r)), ins)
              for ax in _axes(fig) for ins in ax.child_axes if ins.get_visible()]
    gap = GAP_PT * fig.dpi / 72
    lo = np.array([p.min(axis=0) for _, p, _ in items]).reshape(-1, 2) - gap
    hi = np.array([p.max(axis=0) for _, p, _ in items]).reshape(-1, 2)
    out = []
    for i in range(len(items)):
        near = np.flatnonzero(np.all(lo[i + 1:] < hi[i], axis=1) & np.all(hi[i + 1:] > lo[i], axis=1)) + i + 1
        for j in near:
            (a, p, oa), (b, q, ob) = items[i], items[j]
            if oa is ob and (a.startswith("the inset") or b.startswith("the inset")):
                continue  # an inset and its own labels
            if _overlap(p, q, gap):
                where = f" in {_name(oa)}" if oa is ob and hasattr(oa, "get_title") else ""
                out.append(f"{a} and {b} overlap or touch{where}")
    return out[:limit] + ([f"... and {len(out) - limit} more overlaps"] if len(out) > limit else [])


def _style(artist):
    """What a reader matches between a swatch and its curve."""
    from matplotlib.colors import to_rgba
    from matplotlib.lines import Line2D
    if isinstance(artist, Line2D):
        off, seq = getattr(artist, "_unscaled_dash_pattern", (0, None))
        dash = None if artist.get_linestyle() in ("None", " ", "") else tuple(np.round(seq, 2)) if seq else "solid"
        return ("line", to_rgba(artist.get_color(), artist.get_alpha()), dash, artist.get_marker() or "None")
    fc = artist.get_facecolor()
    fc = fc[0] if np.ndim(fc) == 2 and len(fc) else fc
    return ("patch", tuple(to_rgba(fc)) if len(fc) else None, artist.get_hatch() or None, None)


def _same_style(a, b):
    return a[0] == b[0] and a[2:] == b[2:] and a[1] is not None and b[1] is not None and \
        np.allclose(a[1], b[1], atol=0.02)


def _described(s):
    from matplotlib.colors import to_hex
    what = f"colour {to_hex(s[1], keep_alpha=s[1][3] < 1)}" if s[1] is not None else "no colour"
    if s[0] == "line":
        what += f", dashes {s[2]}, marker {s[3]}"
    elif s[2]:
        what += f", hatch {s[2]}"
    return what


def _swatches(fig):
    """Legend entries drawn unlike their curves."""
    from matplotlib.collections import Collection
    from matplotlib.lines import Line2D
    from matplotlib.patches import Patch
    drawn = []
    for ax in _axes(fig):
        drawn += [a for a in _data_lines(ax)] + [p for p in ax.patches if p.get_visible()] + \
            [c for c in _collections(ax) if not isinstance(c, Line2D)]
    styles = [(a.get_label(), _style(a)) for a in drawn if isinstance(a, (Line2D, Patch, Collection))]
    out = []
    for leg in fig.legends + [ax.get_legend() for ax in _axes(fig) if ax.get_legend()]:
        handles = getattr(leg, "legend_handles", None) or leg.legendHandles
        for h, t in zip(handles, leg.get_texts()):
            if not isinstance(h, (Line2D, Patch)):
                continue
            s, label = _style(h), t.get_text()
            same = [st for lab, st in styles if lab == label]
            if any(_same_style(s, st) for st in same) or (not same and any(_same_style(s, st) for _, st in styles)):
                continue
            if same:
                out.append(f"legend entry '{label}': swatch {_described(s)}, its curve {_described(same[0])}")
            else:
                out.append(f"legend entry '{label}' ({_described(s)}) matches no curve, bar or band of the figure")
    return out


_PDF_TOKEN = re.compile(rb"\((?:\\.|[^\\()])*\)|<[0-9A-Fa-f\s]*>|\[|\]|/[^\s/\[\]()<>]+|[-+]?(?:\d+\.?\d*|\.\d+)|[A-Za-z'\"*]+")


def pdf_text_sizes(path):
    """{size in pt at the final size: glyph runs drawn at it} of a PDF figure as written: every
    text-showing operator's font size (Tf) times the scale of its text and transformation matrices,
    the page scaled down to PAGE_WIDTH when wider. Sub- and superscripts and tick exponents are
    runs of their own, so they are measured as printed."""
    with open(path, "rb") as f:
        data = f.read()
    box = re.search(rb"/MediaBox \[\s*([-\d.]+)\s+([-\d.]+)\s+([-\d.]+)\s+([-\d.]+)\s*\]", data)
    width_in = (float(box.group(3)) - float(box.group(1))) / 72.0 if box else PAGE_WIDTH
    page = min(1.0, PAGE_WIDTH / width_in)
    sizes = {}
    for m in re.finditer(rb"<<([^>]*?)>>\s*stream\r?\n", data, re.S):
        end = data.find(b"endstream", m.end())
        raw = data[m.end():end]
        try:
            body = zlib.decompress(raw) if b"FlateDecode" in m.group(1) else raw
        except zlib.error:
            continue
        if b"Tf" not in body or re.search(rb"/Length1|/Subtype\s*/Image", m.group(1)):
            continue  # an embedded font program or an image is not a page's content
        _stream_sizes(body, page, sizes)
    return sizes


def _stream_sizes(body, page, sizes):
    ctm, stack, tm, size, nums, in_text = np.eye(3), [], np.eye(3), None, [], False
    for tok in _PDF_TOKEN.findall(body):
        c = tok[:1]
        if c.isdigit() or c in b"+-.":
            nums.append(float(tok))
            continue
        if tok == b"q":
            stack.append(ctm.copy())
        elif tok == b"Q":
            ctm = stack.pop() if stack else np.eye(3)
        elif tok == b"cm" and len(nums) >= 6:
            a, b, cc, d, e, f = nums[-6:]
            ctm = np.array([[a, b, 0], [cc, d, 0], [e, f, 1]]) @ ctm
        elif tok == b"BT":
            tm, in_text = np.eye(3), True
        elif tok == b"ET":
            in_text = False
        elif tok == b"Tm" and len(nums) >= 6:
            a, b, cc, d, e, f = nums[-6:]
            tm = np.array([[a, b, 0], [cc, d, 0], [e, f, 1]])
        elif tok == b"Tf" and nums:
            size = nums[-1]
        elif tok in (b"Tj", b"TJ", b"'", b'"') and size is not None and in_text:
            scale = math.sqrt(abs(np.linalg.det((tm @ ctm)[:2, :2])))
            pt = round(size * scale * page, 2)
            sizes[pt] = sizes.get(pt, 0) + 1
        if not (c.isdigit() or c in b"+-."):
            if c not in b"(<[]/":
                nums = []


def pdf_small_text(path, min_pt):
    """The PDF's text below min_pt as printed, one sentence per size found."""
    return [f"{n} glyph run(s) of {pt:g} pt in the PDF as printed (at least {min_pt:g}; sub- and superscripts "
            "and tick exponents included)" for pt, n in sorted(pdf_text_sizes(path).items()) if pt < min_pt - 1e-6]


def check(fig, min_pt=MIN_PT):
    """Every defect found, as sentences; [] for a clean figure. min_pt: the smallest text allowed
    at the final size."""
    fig.canvas.draw()
    r = fig.canvas.get_renderer()
    img = np.asarray(fig.canvas.buffer_rgba())[..., :3]
    axes = _axes(fig)
    out = []
    insets = {c for ax in fig.axes for c in ax.child_axes}
    for ax in axes:
        if _empty(ax):
            out.append(f"{_name(ax)} is empty")
            continue
        if ax not in insets:
            out += _clipped_paths(ax)
        out += _blocks(ax, img)
        out += _inset_hides(ax)
    legends = [ax.get_legend() for ax in axes if ax.get_legend()] + list(fig.legends)
    for leg in legends:
        out += _legend_overlaps(fig, leg, axes)
    return out + _too_wide(fig) + _small_text(fig, min_pt) + _cut_off(fig, r) + _overlapping_text(fig, r) + _swatches(fig)
