"""The figures' one style, shared by tools/plots.py and tools/sweep_plots.py.

    import plot_style as S
    fig, axes = S.figure("two", 4.0, 3, 2)   # 7.16 in wide (two columns); "one": 3.5 in
    ax.set_ylabel(S.quantity("e_x", "m"))     # mathtext with its unit: $e_x$ [m]
    styles = S.controller_styles(lst)        # lst: `wmr list --json`; {name: line keywords}
    ax.plot(t, y, **S.line(styles, "ahftsmc"))
    S.shade_windows(ax, S.windows(ts)); S.robust_ylim(ax, [y1, y2], floor=0.05)
    S.onset_inset(ax, series, t0, span); S.finish(fig, handles, labels, title)
    S.save(fig, out_dir, "paper-line-errors")   # PDF and PNG, checked by tools/figure_check.py

Colours come from the controllers' kColor (Okabe-Ito, safe for colour-blind readers); each
controller also has its own dash pattern and marker, so the figures read in greyscale. The
proposed controller (report_lib.REFERENCE) is drawn solid, thicker and on top.
"""
import os
import textwrap

import matplotlib

matplotlib.use("Agg")
import matplotlib.ticker  # noqa: E402
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

import figure_check  # noqa: E402
import report_lib as L  # noqa: E402
import tool_output  # noqa: E402

DPI = 150
ONE_COLUMN = 3.5  # in: one column of a two-column journal page
TWO_COLUMN = 7.16  # in: the text width across both columns
WIDTHS = {"one": ONE_COLUMN, "two": TWO_COLUMN}
MIN_PT = 7  # the smallest text of these figures, as printed
# Okabe and Ito (2008): the controllers' kColor values are taken from it; grey for the unknown.
OKABE_ITO = ("#E69F00", "#56B4E9", "#009E73", "#F0E442", "#0072B2", "#D55E00", "#CC79A7", "#000000")
DASHES = [(0, (5, 1.5)), (0, (4, 1.2, 1, 1.2)), (0, (1.2, 1.2)), (0, (6, 1.5, 1, 1.5, 1, 1.5)), (0, (3, 3)),
          (0, (8, 2)), (0, (1.2, 1.2, 1.2, 3.5)), (0, (8, 1.5, 1, 1.5, 1, 1.5, 1, 1.5))]
MARKERS = ["s", "^", "D", "v", "P", "X", "*", "h", "<", ">"]
REFERENCE_KW = {"color": "k", "lw": 1.0, "ls": (0, (2.5, 2.5)), "label": "reference", "zorder": 1}
WINDOW_COLOUR = "0.9"
PLANT_TITLE = {"analytic": "analytic plant", "mujoco": "MuJoCo plant"}
# defects found by save(), reported by the scripts' main() (exit 1)
DEFECTS = []

plt.rcParams.update({"font.size": 8, "axes.titlesize": 8, "axes.labelsize": 8, "legend.fontsize": 7,
                     "xtick.labelsize": 7, "ytick.labelsize": 7, "figure.titlesize": 8.5, "axes.grid": True,
                     "grid.alpha": 0.3, "grid.linewidth": 0.5, "lines.solid_capstyle": "butt", "pdf.fonttype": 42,
                     "axes.linewidth": 0.6, "xtick.major.width": 0.6, "ytick.major.width": 0.6,
                     "xtick.major.size": 2.5, "ytick.major.size": 2.5, "xtick.minor.size": 1.5,
                     "ytick.minor.size": 1.5, "axes.titlepad": 3, "axes.labelpad": 2, "legend.handlelength": 2.6,
                     "mathtext.fontset": "dejavusans"})
# Sub- and superscripts at 7/8 of their text (matplotlib's 0.7 prints an 8 pt label's subscript at
# 5.6 pt): 8 pt text, the smallest that has any, then keeps them at MIN_PT as printed. A matplotlib
# without the constant leaves them smaller, and the PDF check (figure_check.pdf_small_text) says so.
import matplotlib._mathtext as _mathtext  # noqa: E402
if hasattr(_mathtext, "SHRINK_FACTOR"):
    _mathtext.SHRINK_FACTOR = MIN_PT / 8.0
# units as mathtext, so "m/s^2" prints as m s^-2 with a real superscript
UNITS = {"m": "m", "rad": "rad", "s": "s", "N m": r"N$\,$m", "m/s": r"m$\,$s$^{-1}$", "rad/s": r"rad$\,$s$^{-1}$",
         "m/s^2": r"m$\,$s$^{-2}$", "rad/s^2": r"rad$\,$s$^{-2}$", "N m/s": r"N$\,$m$\,$s$^{-1}$",
         "m^2 s": r"m$^2\,$s", "rad^2 s": r"rad$^2\,$s"}


def figure(width, height, nrows=1, ncols=1, **kw):
    """plt.subplots at the printed size: width "one" (3.5 in) or "two" (7.16 in) columns, height
    in inches."""
    return plt.subplots(nrows, ncols, figsize=(WIDTHS[width], height), **kw)


def unit(u):
    """A unit in mathtext ("m/s^2" -> m s^-2); one it does not know as written."""
    return UNITS.get(u, u)


def quantity(symbol, u=None):
    r"""An axis label: the symbol in mathtext ("e_x", r"\hat d_x") and its unit in brackets."""
    return f"${symbol}$" + (f" [{unit(u)}]" if u else "")


def dash(k):
    """The k-th controller's dash pattern: DASHES, then dash-dots with ever longer dashes, so any
    number of controllers stays apart in greyscale."""
    return DASHES[k] if k < len(DASHES) else (0, (3 + k, 1.5, 1, 1.5))


def controller_styles(lst):
    """{controller: plot keywords}: kColor, a dash pattern and marker by display order; the
    proposed controller solid, thick and on top."""
    out, k = {}, 0
    for c in lst["controllers"]:
        name = c["name"]
        if name == L.REFERENCE:
            out[name] = {"color": c.get("color", OKABE_ITO[5]), "ls": "-", "lw": 1.5, "marker": "o", "zorder": 6}
        else:
            out[name] = {"color": c.get("color", "0.5"), "ls": dash(k), "lw": 0.9,
                         "marker": MARKERS[k % len(MARKERS)], "zorder": 4}
            k += 1
    return out


# colours for controllers `wmr list` does not know (a Python controller): Paul Tol's muted
# scheme, each one used at most once beside the listed controllers' kColor
EXTRA_COLOURS = ("#332288", "#88CCEE", "#44AA99", "#117733", "#999933", "#DDCC77", "#CC6677", "#882255", "#AA4499")


def style_of(styles, c):
    """Controller c's plot keywords; a controller the list does not know gets its own, the first
    time it is asked for (an unused colour, the next dash pattern and marker), kept in styles."""
    if c not in styles:
        k = sum(1 for n in styles if n != L.REFERENCE)
        used = {str(s.get("color", "")).lower() for s in styles.values()}
        free = [x for x in EXTRA_COLOURS if x.lower() not in used]
        colour = free[0] if free else f"C{k % 10}"
        styles[c] = {"color": colour, "ls": dash(k), "lw": 0.9, "marker": MARKERS[k % len(MARKERS)], "zorder": 4}
    return styles[c]


def line(styles, c, i=0, label=None):
    """Keywords for ax.plot of controller c; i staggers the markers between controllers."""
    s = dict(style_of(styles, c))
    s.update(markevery=(0.03 + 0.025 * i, 0.16), markersize=3.0, markerfacecolor="white", markeredgewidth=0.7,
             label=c if label is None else label)
    return s


def windows(ts, gap=0.5):
    """[(start, end)] where an injected disturbance acts (any of dx, dy, dtheta non-zero), merging
    gaps shorter than `gap` seconds (a sine crossing zero)."""
    t = np.asarray(ts["t"])
    on = np.zeros(len(t), bool)
    for k in ("dx", "dy", "dtheta"):
        if k in ts:
            on |= np.asarray(ts[k]) != 0
    out = []
    for i in np.flatnonzero(on):
        if out and t[i] - out[-1][1] <= gap:
            out[-1][1] = t[i]
        else:
            out.append([t[i], t[i]])
    return [(a, b) for a, b in out]


def shade_windows(ax, wins, label=True):
    for i, (a, b) in enumerate(wins):
        ax.axvspan(a, b, color=WINDOW_COLOUR, lw=0, zorder=0, label="disturbance acts" if label and i == 0 else None)


def window_handle():
    return matplotlib.patches.Patch(color=WINDOW_COLOUR, label="disturbance acts")


def robust_ylim(ax, arrays, floor, pad=0.08):
    """y limits from the data, but at least `floor` tall (centred on the data): a signal that only
    chatters about zero (1e-4) is drawn as a flat line, not stretched into a solid block."""
    vals = np.concatenate([np.asarray(a, float).ravel() for a in arrays]) if arrays else np.zeros(1)
    vals = vals[np.isfinite(vals)]
    lo, hi = (float(vals.min()), float(vals.max())) if vals.size else (0.0, 0.0)
    span = hi - lo
    if span < floor:
        mid = 0.5 * (lo + hi)
        lo, hi, span = mid - floor / 2, mid + floor / 2, floor
    ax.set_ylim(lo - pad * span, hi + pad * span)


def _display_points(ax, xs, ys):
    pts = ax.transData.transform(np.column_stack([xs, ys]))
    return ax.transAxes.inverted().transform(pts)


def _box_cost(pts, box):
    x0, y0, w, h = box
    inside = (pts[:, 0] > x0) & (pts[:, 0] < x0 + w) & (pts[:, 1] > y0) & (pts[:, 1] < y0 + h)
    return int(inside.sum())


def emptiest_box(ax, series, w, h, avoid=None):
    """The corner box (axes fraction x, y, w, h) that covers the fewest data points; `avoid` is an
    (x0, x1) data range that must stay visible (the zoomed region)."""
    pts = [_display_points(ax, x, y) for x, y in series]
    pts = np.concatenate(pts) if pts else np.zeros((0, 2))
    # m: side margin; t: room above a top inset for half its top tick label; b: under a bottom
    # inset for its x tick labels; l: left of a left inset for its y tick labels
    m, t, b, l = 0.02, 0.06, 0.15, 0.14
    boxes = [(1 - m - w, 1 - t - h, w, h), (1 - m - w, b, w, h), (l, 1 - t - h, w, h), (l, b, w, h),
             (0.5 - w / 2, 1 - t - h, w, h), (0.5 - w / 2, b, w, h)]
    if avoid is not None:
        a0, a1 = (ax.transAxes.inverted().transform(ax.transData.transform((v, 0)))[0] for v in avoid)
        boxes = [b for b in boxes if b[0] > a1 or b[0] + b[2] < a0] or boxes
    return min(boxes, key=lambda b: _box_cost(pts, b)), pts


def onset_inset(ax, series, styles_kw, t0, span, size=(0.4, 0.42)):
    """A zoom on [t0 - span/8, t0 + span] like the paper's insets; series: [(t, y)] with their plot
    keywords in styles_kw. None (no inset) where the data there only differ by numerical noise."""
    xlim = (t0 - span / 8, t0 + span)
    if is_noise(ax, series, xlim):
        return None
    ins = zoom_inset(ax, series, styles_kw, xlim, None, size)
    ins.axvline(t0, color="0.35", lw=0.7, ls=":")
    return ins


NOISE = 1e-6  # of the panel's y range: a zoom on less shows rounding, not the signal
INSET_FLOOR = 1e-4  # m or rad: the primary index's tie floor (report_lib.TIE_ABS); a zoom on less shows nothing it resolves


def is_noise(ax, series, xlim):
    """True when every series within xlim spans less than NOISE of the panel's y range or less than
    INSET_FLOOR: an inset would stretch rounding or contact noise into a block."""
    vals = []
    for x, y in series:
        x, y = np.asarray(x), np.asarray(y)
        vals.append(y[(x >= xlim[0]) & (x <= xlim[1]) & np.isfinite(y)])
    vals = np.concatenate(vals) if vals else np.zeros(0)
    if vals.size == 0:
        return True
    lo, hi = ax.get_ylim()
    return float(np.ptp(vals)) < max(NOISE * abs(hi - lo), INSET_FLOOR)


class InnerLocator(matplotlib.ticker.MaxNLocator):
    """MaxNLocator without the ticks within `margin` of the view's ends (an inset's label there runs
    past its box or into the other axis' labels); the one nearest the middle when none is left."""

    def __init__(self, nbins, margin=0.1):
        super().__init__(nbins)
        self.margin = margin

    def __call__(self):
        lo, hi = sorted(self.axis.get_view_interval())
        ticks = super().__call__()
        m = self.margin * (hi - lo)
        inner = [t for t in ticks if lo + m <= t <= hi - m]
        if inner or not len(ticks):
            return inner
        return [min(ticks, key=lambda t: abs(t - 0.5 * (lo + hi)))]


def zoom_inset(ax, series, styles_kw, xlim, ylim, size):
    """An inset redrawing `series` within xlim (and ylim; None: the data's range there), placed in
    the emptiest corner; the panel's y range is opened up (up to twice) when every corner would
    hide data."""
    box = None
    for _ in range(3):
        box, pts = emptiest_box(ax, series, *size, avoid=xlim)
        if _box_cost(pts, box) <= 0.002 * max(len(pts), 1):
            break
        lo, hi = ax.get_ylim()
        grow = (hi - lo) * 0.55
        ax.set_ylim(lo, hi + grow) if box[1] > 0.5 else ax.set_ylim(lo - grow, hi)
    ins = ax.inset_axes(box)
    sel = []
    for (x, y), kw in zip(series, styles_kw):
        x, y = np.asarray(x), np.asarray(y)
        m = (x >= xlim[0]) & (x <= xlim[1])
        if ylim is not None:
            m &= (y >= ylim[0]) & (y <= ylim[1])
        kw = {k: v for k, v in kw.items() if k not in ("label", "markevery", "marker")}
        ins.plot(x[m], y[m], **kw)
        sel.append(y[m])
    ins.set_xlim(*xlim)
    if ylim is None:
        robust_ylim(ins, sel, floor=1e-9, pad=0.12)
    else:
        ins.set_ylim(*ylim)
    ins.tick_params(labelsize=MIN_PT, length=2, pad=1)
    # few ticks, none at the inset's y edges: a label there runs past the inset or into the x labels
    ins.xaxis.set_major_locator(matplotlib.ticker.MaxNLocator(3))
    ins.yaxis.set_major_locator(InnerLocator(3))
    ins.grid(alpha=0.25)
    ins.set_facecolor("white")
    ins.patch.set_alpha(0.95)
    _, connectors = ax.indicate_inset_zoom(ins, edgecolor="0.35", lw=0.7)
    for c in connectors:  # the box alone: connectors would cross the data
        c.set_visible(False)
    return ins


def _fit_suptitle(fig, title, r, **kw):
    """The suptitle wrapped until it fits the figure's width (kw: its placement)."""
    words = title.split()
    width = len(title)
    while True:
        t = fig.suptitle(textwrap.fill(title, width), **kw)
        if t.get_window_extent(r).width <= 0.98 * fig.bbox.width or width <= 20 or len(words) < 2:
            return t
        width = int(width * 0.9)


def _title(fig, title, r):
    """The suptitle at the top, wrapped to the figure's width; its lower edge (figure fraction)."""
    if not title:
        return 1.0
    return _fit_suptitle(fig, title, r, y=0.995, va="top").get_window_extent(r).y0 / fig.bbox.height


def wrapped_title(fig, title):
    """The suptitle wrapped to the figure's width, for a figure laid out without finish(): at
    matplotlib's own position, which a constrained layout makes room for (it leaves a placed one)."""
    return _fit_suptitle(fig, title, fig.canvas.get_renderer())


def _plain(v, _pos=None):
    """A log axis's tick label in full-size characters: 0.001 to 1000 as decimals, else 1e-5."""
    if v <= 0:
        return ""
    e = int(np.floor(np.log10(v) + 1e-9))
    if -3 <= e <= 3:
        return f"{v:.6f}".rstrip("0").rstrip(".")
    return f"{v:.0e}".replace("e-0", "e-").replace("e+0", "e").replace("e+", "e")


class _PlainLog(matplotlib.ticker.LogFormatter):
    """matplotlib's choice of which log ticks to label (minor ones too where the range is short),
    each written by _plain."""

    def _num_to_string(self, x, vmin, vmax):
        return _plain(x)


def plain_log_ticks(fig):
    """Every log axis left with matplotlib's 10^n labels (their exponents print at 0.7 of the tick
    text) labelled in full-size characters instead (_plain), the same ticks labelled; axes
    labelled otherwise are kept."""
    for ax in fig.axes:
        for a in (ax.xaxis, ax.yaxis):
            if a.get_scale() != "log":
                continue
            for get, put in ((a.get_major_formatter, a.set_major_formatter), (a.get_minor_formatter, a.set_minor_formatter)):
                old = get()
                if isinstance(old, matplotlib.ticker.LogFormatterSciNotation):
                    put(_PlainLog(base=old._base, labelOnlyBase=old.labelOnlyBase, minor_thresholds=old.minor_thresholds,
                                  linthresh=old._linthresh))


def finish(fig, handles, labels, title, ncol=None):
    """Title (wrapped to the width) and one legend above the panels, outside the data, in as many
    columns as fit the width (at most ncol); then the layout."""
    plain_log_ticks(fig)
    r = fig.canvas.get_renderer()  # extents need a renderer, not a full draw
    below = _title(fig, title, r)
    ncol = min(ncol or len(labels), len(labels))
    leg = None
    while labels:
        leg = fig.legend(handles, labels, loc="upper center", ncol=ncol, frameon=False,
                         bbox_to_anchor=(0.5, below - 0.004), handlelength=2.6, columnspacing=1.0,
                         handletextpad=0.5, borderaxespad=0.2)
        if ncol == 1 or leg.get_window_extent(r).width <= 0.98 * fig.bbox.width:
            break
        leg.remove()
        ncol -= 1
    top = (leg.get_window_extent(r).y0 if leg else below * fig.bbox.height) / fig.bbox.height - 0.005
    fig.tight_layout(rect=(0, 0, 1, top))
    # tight_layout also leaves room for the suptitle: close the gap under the legend
    used = max(ax.get_tightbbox(r).y1 for ax in fig.axes) / fig.bbox.height
    if used < top:
        fig.subplots_adjust(top=fig.subplotpars.top + (top - used))
    # the taller panels may take a tick more, whose label then reaches into the legend: lower them
    for _ in range(3):
        used = max(ax.get_tightbbox(r).y1 for ax in fig.axes) / fig.bbox.height
        if used <= top + 1e-6:
            break
        fig.subplots_adjust(top=fig.subplotpars.top - (used - top))
    return leg


def log_ticks(ax, axis="y"):
    """At least three labelled ticks on a log axis that spans under two decades (where the default
    labels one or two powers of ten): the coarsest of 1-2-5, 1-1.5-2-3-4-5-6-8 and every
    integer multiple per decade that gives three, written plainly."""
    a = ax.yaxis if axis == "y" else ax.xaxis
    lo, hi = sorted(ax.get_ylim() if axis == "y" else ax.get_xlim())
    if lo <= 0 or hi / lo >= 100:
        return
    decades = 10.0 ** np.arange(np.floor(np.log10(lo)) - 1, np.ceil(np.log10(hi)) + 1)
    # labels at least two text heights apart, at the panel's height now (the layout shrinks it a little)
    size = (a.get_ticklabels() or [matplotlib.text.Text(fontsize=MIN_PT)])[0].get_fontsize()
    height = (ax.get_window_extent().height if axis == "y" else ax.get_window_extent().width) * 72 / ax.figure.dpi
    gap = 2.0 * size / max(height, 1.0) * np.log10(hi / lo)
    for subs in ((1.0, 2.0, 5.0), (1.0, 1.5, 2.0, 3.0, 4.0, 5.0, 6.0, 8.0), tuple(range(1, 10))):
        ticks = []
        for v in sorted(d * m for d in decades for m in subs if lo <= d * m <= hi):
            if not ticks or np.log10(v / ticks[-1]) >= gap:
                ticks.append(v)
        if len(ticks) >= 3:
            break
    a.set_major_locator(matplotlib.ticker.FixedLocator(ticks))
    a.set_major_formatter(matplotlib.ticker.FuncFormatter(lambda v, _: f"{v:.3g}"))
    a.set_minor_formatter(matplotlib.ticker.NullFormatter())


def _declutter_insets(fig):
    """An inset's y tick label that runs into an x tick label at its corner is left out, and of x
    (or y) tick labels that run into each other (a narrow or a short inset) every other one."""
    fig.canvas.draw()
    r = fig.canvas.get_renderer()
    for ax in fig.axes:
        for ins in ax.child_axes:
            xs = [t for t in ins.get_xticklabels() if t.get_visible() and t.get_text()]
            if any(figure_check.texts_overlap(a, b, r) for a, b in zip(xs, xs[1:])):
                for t in xs[1::2]:
                    t.set_visible(False)
                xs = xs[::2]
            ys = [t for t in ins.get_yticklabels() if t.get_visible() and t.get_text()]
            if any(figure_check.texts_overlap(a, b, r) for a, b in zip(ys, ys[1:])):  # a short inset
                for t in ys[1::2]:
                    t.set_visible(False)
            for y in ins.get_yticklabels():
                if y.get_visible() and y.get_text() and any(figure_check.texts_overlap(y, x, r) for x in xs):
                    y.set_visible(False)


def save(fig, out_dir, stem):
    """stem.pdf (vector) and stem.png (DPI), with no date or version in either file, so the same data
    give the same bytes; the figure is checked first and its defects collected in DEFECTS."""
    plain_log_ticks(fig)
    _declutter_insets(fig)
    DEFECTS.extend(f"{stem}: {d}" for d in figure_check.check(fig, MIN_PT))
    png = os.path.join(out_dir, stem + ".png")
    # each file beside its target, then renamed: a reader never sees half a figure
    tool_output.replace_with(png, lambda t: fig.savefig(t, format="png", dpi=DPI, metadata={"Software": None}), ".png")
    pdf = os.path.join(out_dir, stem + ".pdf")
    tool_output.replace_with(pdf, lambda t: fig.savefig(
        t, format="pdf", metadata={"Creator": None, "Producer": None, "CreationDate": None, "ModDate": None}), ".pdf")
    plt.close(fig)
    # the text as printed, measured in the file: sub- and superscripts are sizes of their own
    DEFECTS.extend(f"{stem}.pdf: {d}" for d in figure_check.pdf_small_text(pdf, MIN_PT))
    return png


def exit_on_defects(prog):
    if DEFECTS:
        raise SystemExit(f"{prog}: figure defects (tools/figure_check.py):\n  " + "\n  ".join(DEFECTS))
