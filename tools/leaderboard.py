#!/usr/bin/python3
"""The leaderboard page: the benchmark's results as one static HTML file beside its figures
(results/index.html, written by tools/report.py --page): the verdict first, a table of every
controller per suite, condition set and plant that sorts by any column (JavaScript written here,
no server, no network), what the verdict depends on, the scorecards, and each scenario's
drill-down (its values, bars against the scenario's best, the paths on the contact plant drawn
inline, the figures and the video where the main job made them).

Every number comes from the runs, as in the report. Deterministic: the same runs give the same
bytes. A link into the runs folder (results/runs/, not committed) is marked `data-local` and
resolves once tools/run.sh has run.
"""
import csv
import html
import math
import os
import re
import statistics

import report_lib as L
import report_protocol as RP
import report_suite as RS
import plot_style as S

E = html.escape
NO_VALUE = "\u2013"  # what a cell without a value shows
PATH_POINTS = 120  # points of a drawn path (the drill-down's sketch; the figures have the rest)


def inline(md, links_from, page_dir):
    """One line of the report's Markdown (bold, code, links) as HTML; a relative link, written
    for a file in `links_from`, rebased to the page's folder."""
    out, pos = [], 0
    pat = re.compile(r"\*\*(.+?)\*\*|`([^`]+)`|\[([^\]]+)\]\(([^)\s]+)\)")
    for m in pat.finditer(md):
        out.append(E(md[pos:m.start()]))
        if m.group(1) is not None:
            out.append(f"<strong>{inline(m.group(1), links_from, page_dir)}</strong>")
        elif m.group(2) is not None:
            out.append(f"<code>{E(m.group(2))}</code>")
        else:
            out.append(f'<a href="{E(rebase(m.group(4), links_from, page_dir))}">{inline(m.group(3), links_from, page_dir)}</a>')
        pos = m.end()
    return "".join(out) + E(md[pos:])


def rebase(link, links_from, page_dir):
    if link.startswith("#") or re.match(r"(https?|mailto):", link, re.I):
        return link
    if re.match(r"[A-Za-z][A-Za-z0-9+.-]*:", link):  # javascript:, data:, file: ... never a link on the page
        return "#"
    path, _, frag = link.partition("#")
    rel = os.path.relpath(os.path.join(links_from, path), page_dir).replace(os.sep, "/")
    return rel + ("#" + frag if frag else "")


def judge(runs):
    """(verdicts, the tie floor, where it comes from): the runs' declared floor (metrics.tie_floor)
    where every run declares one, else the report's default."""
    if any((r["scn"] or {}).get("metrics", {}).get("tie_floor") is not None for r in runs.values()):
        v, _, f, _ = RP.judge(runs)  # every run must then declare the same: mixed floors are an InputError
        return v, f, "the runs' metrics.tie_floor"
    v = RS.verdicts(RS.tables(runs, "primary"), "m")
    return v, L.TIE_ABS["m"], "the report's default (these runs declare none)"


def field(label, short, runs, note=""):
    """One suite under one condition set (label; short: the table's words for it): its verdicts,
    rows and what it depends on."""
    v, f, f_from = judge(runs)
    sums = RP.summaries(runs)
    cond = RP.conditions_of(runs)
    rows = []
    for p, x in v.items():
        for c in sorted(sums[p], key=lambda c: (x["ranks"].get(c, math.inf), L.order_key(c))):
            s = sums[p][c]
            done = [r["metrics"] for (sc, pp, cc), r in runs.items() if pp == p and cc == c and r["metrics"]["complete"]]
            rows.append({"plant": p, "controller": c, "rank": x["ranks"].get(c), "median": s["median"], "worst": s["worst"],
                         "worst_scenario": s["worst_scenario"], "failed": sum(s["failures"].values()),
                         "failures": RP.failure_words(s["failures"]), "runs": s["runs"],
                         "effort": _median(done, "control_effort"), "chattering": _median(done, "chattering"),
                         "saturation": s["saturation"], "best": c == x["best"]})
    return {"label": label, "short": short, "runs": runs, "v": v, "floor": f, "floor_from": f_from, "rows": rows, "note": note,
            "conditions": cond, "conditions_words": RP.conditions_words(runs), "pairs": RP.n_pairs(v),
            "scenarios": max(x["scenarios"] for x in v.values()),
            "controllers": sorted({c for (_, _, c) in runs}, key=L.order_key)}


def _median(ms, key):
    vals = [x for x in (L.index(m, key) for m in ms) if x is not None and math.isfinite(x)]
    return statistics.median(vals) if vals else None


# ---------------------------------------------------------------- HTML pieces

def num(v, scale=1.0, digits=3):
    """(cell text, its sort value): a value shown to `digits` significant digits; none sorts last."""
    if v is None or (isinstance(v, float) and not math.isfinite(v)):
        return NO_VALUE, ""
    x = v * scale
    return (f"{x:.0f}" if abs(x) >= 10 ** digits else L.fmt(x, digits)), repr(float(v))


COLUMNS = (("suite", "suite and conditions", "num"), ("plant", "plant", "text"), ("controller", "controller", "text"),
           ("rank", "mean rank", "num"), ("median", "median [mm]", "num"), ("worst", "worst [mm]", "num"),
           ("worst_scenario", "worst scenario", "text"), ("failed", "failed runs", "num"),
           ("effort", "effort, median", "num"), ("chattering", "chattering, median", "num"),
           ("saturation", "saturated from 5 s, median", "num"))


def board(fields):
    """The sortable table: one row per suite x plant x controller."""
    units = {"effort": L.unit_of("control_effort"), "chattering": L.unit_of("chattering")}
    head = "".join(f'<th scope="col" data-key="{k}" data-type="{t}" tabindex="0">{E(label)}'
                   f'{" [" + E(units[k]) + "]" if k in units and units[k] else ""}</th>' for k, label, t in COLUMNS)
    body = []
    for i, fd in enumerate(fields):
        for r in fd["rows"]:
            cells = []
            for k, _, t in COLUMNS:
                if k == "suite":
                    text, sv = fd["short"], str(i)
                elif t == "text":
                    text = r[k] or NO_VALUE
                    sv = r[k] or ""  # a missing one sorts last
                elif k in ("median", "worst"):
                    text, sv = num(r[k], 1000.0)
                elif k == "rank":
                    text, sv = num(r[k])
                elif k == "failed":
                    text, sv = str(r[k]), str(r[k])
                    if r[k]:
                        text += f" ({r['failures']})"
                else:
                    text, sv = num(r[k], 1.0, 3 if k != "saturation" else 2)
                cls = ' class="best"' if k == "controller" and r["best"] else ""
                cells.append(f'<td data-v="{E(sv)}"{cls}>{E(text)}</td>')
            body.append(f'<tr data-field="{i}">' + "".join(cells) + "</tr>")
    return (f'<table id="board" class="sortable"><thead><tr>{head}</tr></thead>\n<tbody>\n' + "\n".join(body)
            + "\n</tbody></table>")


def depends(fields):
    """What each verdict depends on: the field, the conditions, the floor."""
    out = []
    for fd in fields:
        cond = f"<code>{E(fd['conditions'])}</code> ({E(fd['conditions_words'])})" if fd["conditions"] else E(fd["conditions_words"])
        out.append(f"<li><strong>{E(fd['label'])}</strong>: {fd['scenarios']} scenarios; the field: "
                   f"{E(', '.join(fd['controllers']))}, so Holm's correction runs over {fd['pairs']} pairs on "
                   f"{len(fd['v'])} plants (adding an entrant re-runs it over the new set of pairs: every verdict here "
                   f"can move); conditions: {cond}; tie floor {E(L.fmt(fd['floor']))} m, {E(fd['floor_from'])}."
                   + (f" {E(fd['note'])}" if fd["note"] else "") + "</li>")
    return "<ul>\n" + "\n".join(out) + "\n</ul>"


def figure(src, caption, page_dir):
    if not os.path.exists(os.path.join(page_dir, src)):
        return ""
    return (f'<figure><a href="{E(src)}"><img src="{E(src)}" alt="{E(caption)}" loading="lazy"></a>'
            f"<figcaption>{E(caption)}</figcaption></figure>")


def bars(values, styles):
    """Inline SVG: each controller's primary index over the scenario's best (log scale, failed runs
    marked); values: [(controller, value or None, failure words)]."""
    ok = [v for _, v, _ in values if v is not None and math.isfinite(v) and v > 0]
    if not ok:
        return ""
    best, w, row = min(ok), 360, 14
    top = max(max(ok) / best, 2.0)
    span = math.log(top)
    out = [f'<svg class="bars" width="{w + 190}" height="{row * len(values) + 6}" role="img" '
           f'aria-label="primary index over the best">']
    for i, (c, v, why) in enumerate(values):
        y = i * row + 3
        out.append(f'<text x="0" y="{y + 10}">{E(c)}</text>')
        if v is None:
            out.append(f'<text x="80" y="{y + 10}" class="fail">failed: {E(why)}</text>')
            continue
        if not (math.isfinite(v) and v > 0):
            out.append(f'<text x="80" y="{y + 10}">{E(num(v, 1000.0)[0])} mm</text>')
            continue
        r = v / best if best > 0 else 1.0
        bw = 4 + (w - 4) * (math.log(r) / span if span > 0 else 0)
        colour = S.style_of(styles, c)["color"]
        out.append(f'<rect x="80" y="{y + 1}" width="{bw:.1f}" height="{row - 4}" fill="{E(colour)}"></rect>'
                   f'<text x="{80 + bw + 4:.1f}" y="{y + 10}">x{L.fmt(r, 3)}</text>')
    return "".join(out) + "</svg>"


def read_path(run_dir, n=PATH_POINTS):
    """(reference, path) of a run, each n points at most, from its timeseries.csv; None without one."""
    p = os.path.join(run_dir, "timeseries.csv")
    if not os.path.exists(p):
        return None
    with open(p, newline="") as f:
        rows = list(csv.DictReader(f))
    if not rows:
        return None
    step = max(1, len(rows) // n)
    pick = rows[::step] + ([rows[-1]] if (len(rows) - 1) % step else [])
    return ([(float(r["xd"]), float(r["yd"])) for r in pick], [(float(r["x"]), float(r["y"])) for r in pick])


def paths_svg(paths, styles, size=300):
    """Inline SVG of the reference (dashed) and each controller's path, equal axes."""
    pts = [q for ref, path in paths.values() for q in ref + path]
    if not pts:
        return ""
    x0, x1 = min(q[0] for q in pts), max(q[0] for q in pts)
    y0, y1 = min(q[1] for q in pts), max(q[1] for q in pts)
    span = max(x1 - x0, y1 - y0, 1e-9)
    pad = 0.05 * span

    def xy(q):
        return f"{(q[0] - x0 + pad) / (span + 2 * pad) * size:.1f},{size - (q[1] - y0 + pad) / (span + 2 * pad) * size:.1f}"
    ref = next(iter(paths.values()))[0]
    out = [f'<svg class="paths" width="{size}" height="{size}" viewBox="0 0 {size} {size}" role="img" '
           f'aria-label="paths on the contact plant"><rect width="{size}" height="{size}" fill="#fafafa"></rect>',
           f'<polyline points="{" ".join(xy(q) for q in ref)}" fill="none" stroke="#000" stroke-dasharray="4 3" '
           f'stroke-width="1"><title>reference</title></polyline>']
    for c, (_, path) in paths.items():
        colour = S.style_of(styles, c)["color"]
        out.append(f'<polyline points="{" ".join(xy(q) for q in path)}" fill="none" stroke="{E(colour)}" '
                   f'stroke-width="1.2"><title>{E(c)}</title></polyline>')
    return "".join(out) + "</svg>"


def scenario_block(fd, i, sc, styles, figures_rel, page_dir):
    """One scenario's drill-down: values per controller and plant, bars, the paths, figures, video."""
    runs = {k: r for k, r in fd["runs"].items() if k[0] == sc}
    plants = sorted({p for (_, p, _) in runs}, key=L.plant_key)
    cs = sorted({c for (_, _, c) in runs}, key=L.order_key)
    desc = next((r["scn"].get("description", "") for r in runs.values() if r["scn"]), "")
    head = "".join(f"<th>{E(p)} [mm]</th>" for p in plants)
    rows, per_plant = [], {p: [] for p in plants}
    for c in cs:
        cells = []
        for p in plants:
            r = runs.get((sc, p, c))
            m = r["metrics"] if r else None
            if m is None:
                cells.append(f"<td>{NO_VALUE}</td>")
                continue
            if m["complete"]:
                v = L.index(m, "primary")
                cells.append(f"<td>{E(num(v, 1000.0)[0])}</td>")
                per_plant[p].append((c, v, ""))
            else:
                why = L.FAILURE_LABELS.get(L.classify_failure(m.get("failure"), m.get("failure_reason")), "failed")
                cells.append(f'<td class="fail">failed: {E(why)}</td>')
                per_plant[p].append((c, None, why))
        rows.append(f"<tr><th scope=\"row\">{E(c)}</th>{''.join(cells)}</tr>")
    parts = [f'<details id="f{i}-{E(sc)}"><summary><strong>{E(sc)}</strong> {E(desc)}</summary>',
             f"<table><thead><tr><th>controller</th>{head}</tr></thead><tbody>{''.join(rows)}</tbody></table>"]
    for p in plants:
        b = bars(per_plant[p], styles)
        if b:
            parts.append(f"<p>{E(p)}: primary index over the scenario's best</p>{b}")
    contact = "mujoco" if "mujoco" in plants else plants[-1]
    paths = {}
    for c in cs:
        r = runs.get((sc, contact, c))
        got = read_path(r["dir"]) if r else None
        if got:
            paths[c] = got
    if paths:
        parts.append(f"<p>Paths on the {E(contact)} plant (reference dashed; hover a line for its controller):</p>"
                     + paths_svg(paths, styles))
    kinds = r"(trajectory|states|errors|inputs|observer|indices|plant-gap)"  # tools/plots.py's, two columns wide
    figs = sorted(f for f in os.listdir(os.path.join(page_dir, figures_rel))
                  if re.fullmatch(re.escape(sc) + "-" + kinds + r"\.png", f)) if os.path.isdir(os.path.join(page_dir, figures_rel)) else []
    parts += [figure(f"{figures_rel}/{f}", f[len(sc) + 1:-4], page_dir) for f in figs]
    for (s, p, c), r in sorted(runs.items()):
        video = os.path.join(r["dir"], "video.mp4")
        if os.path.exists(video):
            rel = os.path.relpath(video, page_dir).replace(os.sep, "/")
            local = ' data-local="tools/run.sh"' if not rel.startswith("figures/") else ""
            parts.append(f'<p>Video, {E(c)} on the {E(p)} plant: <a href="{E(rel)}"{local}>video.mp4</a></p>'
                         f'<video controls preload="none" width="480" src="{E(rel)}"{local}></video>')
    return "\n".join(parts) + "</details>"


STYLE = """
body{font:15px/1.45 system-ui,-apple-system,"Segoe UI",sans-serif;margin:0 auto;max-width:1180px;padding:0 16px 40px;color:#1a1a1a}
h1{font-size:1.6em;margin:.6em 0 .2em}h2{margin-top:1.6em;border-bottom:1px solid #ccc}
table{border-collapse:collapse;font-size:13px;margin:.4em 0 1em}
th,td{border:1px solid #c8c8c8;padding:3px 6px;text-align:left;vertical-align:top}
#board thead th{background:#dde6f0;cursor:pointer;white-space:nowrap;position:sticky;top:0}
#board thead th[aria-sort=ascending]::after{content:" \\25B2"}#board thead th[aria-sort=descending]::after{content:" \\25BC"}
#board tbody tr:nth-child(even){background:#f5f7fa}td.best{font-weight:bold}
.fail{color:#b00020}figure{display:inline-block;margin:6px;max-width:560px;vertical-align:top}
figure img{max-width:100%;border:1px solid #ddd}figcaption{font-size:12px;color:#555}
details{margin:4px 0;padding:4px 8px;border:1px solid #ddd;border-radius:4px}summary{cursor:pointer}
svg text{font:11px sans-serif}.sub{color:#555;margin-top:0}code{background:#f2f2f2;padding:0 2px}
"""

# the table sorts by a header's column, ascending then descending; values from data-v, empty last
SCRIPT = """
(function(){
  function sortBy(table, th){
    var i = Array.prototype.indexOf.call(th.parentNode.children, th);
    var num = th.getAttribute('data-type') === 'num';
    var dir = th.getAttribute('aria-sort') === 'ascending' ? 'descending' : 'ascending';
    var ths = th.parentNode.children;
    for (var k = 0; k < ths.length; k++) ths[k].removeAttribute('aria-sort');
    th.setAttribute('aria-sort', dir);
    var tb = table.tBodies[0], rows = Array.prototype.slice.call(tb.rows);
    var sign = dir === 'ascending' ? 1 : -1;
    rows.sort(function(a, b){
      var x = a.cells[i].getAttribute('data-v'), y = b.cells[i].getAttribute('data-v');
      if (x === '' || y === '') return (x === '') - (y === '');
      if (num) { x = parseFloat(x); y = parseFloat(y); }
      return x < y ? -sign : x > y ? sign : 0;
    });
    for (var r = 0; r < rows.length; r++) tb.appendChild(rows[r]);
  }
  var tables = document.querySelectorAll('table.sortable');
  for (var t = 0; t < tables.length; t++) (function(table){
    var ths = table.tHead.rows[0].cells;
    for (var k = 0; k < ths.length; k++) (function(th){
      th.addEventListener('click', function(){ sortBy(table, th); });
      th.addEventListener('keydown', function(e){ if (e.key === 'Enter') sortBy(table, th); });
    })(ths[k]);
  })(tables[t]);
})();
"""


def entrant_rows(entrants_dir):
    """The published entrants (tools/evaluate.py --publish): [(folder name, entry.json's record)],
    by name; a folder without entry.json is not one, an unreadable record an error naming it."""
    import json
    rows = []
    if not os.path.isdir(entrants_dir):
        return rows
    for d in sorted(os.listdir(entrants_dir)):
        f = os.path.join(entrants_dir, d, "entry.json")
        # staging, a file, or a folder of someone else's: not an entrant, left as it is
        if d.startswith(".") or not os.path.isdir(os.path.join(entrants_dir, d)) or not os.path.isfile(f):
            continue
        try:
            with open(f) as fh:
                e = json.load(fh)
            e["standing"].items()
        except (OSError, ValueError, KeyError, AttributeError, TypeError) as ex:
            raise L.InputError(f"{f}: not a published entrant's record ({type(ex).__name__}: {ex})")
        rows.append((d, e))
    return rows


def _standing_words(x):
    fails = sum((x.get("failures") or {}).values())
    return (f"rank {x['rank']} of {x['of']}, median {num(x['median'], 1000.0)[0]} mm, worst "
            f"{num(x['worst'], 1000.0)[0]} mm, {fails} failed")


def entrants_markdown(entrants_dir):
    """results/entrants/README.md: every published entrant, its protocol, gains and standing per plant."""
    out = ["# Published entrants", "",  # evaluate.ENTRANTS_HEAD: --publish rewrites only a list that starts so
           "Controllers evaluated by `tools/evaluate.py --publish` beside the committed field (each folder holds its "
           "report, page, figures and gains). The benchmark's own verdict (results/README.md) is of the committed "
           "field; an entrant's rank is from its own evaluation, beside that field at its commit.", "",
           "| entrant | protocol | gains | " + " | ".join(["standing per plant"]) + " | commit |", "|---|---|---|---|---|"]
    for d, e in entrant_rows(entrants_dir):
        st = "; ".join(f"{p}: {_standing_words(x)}" for p, x in e["standing"].items())
        out.append(f"| [{e.get('name', d)}]({d}/README.md) ([page]({d}/index.html)) | {e.get('protocol', '?')} | "
                   f"{'given' if e.get('given_gains') else 'tuned'} | {st} | {(e.get('commit') or 'unknown')[:12]} |")
    return "\n".join(out) + "\n"


def entrants_html(entrants_dir, page_dir):
    """The page's section of published entrants (none: nothing)."""
    rows = entrant_rows(entrants_dir)
    if not rows:
        return []
    rel = os.path.relpath(entrants_dir, page_dir).replace(os.sep, "/")
    body = []
    for d, e in rows:
        st = "; ".join(f"{p}: {_standing_words(x)}" for p, x in e["standing"].items())
        body.append(f'<tr><td><a href="{E(rel)}/{E(d)}/index.html">{E(e.get("name", d))}</a></td>'
                    f'<td>{E(str(e.get("protocol", "?")))}</td><td>{"given" if e.get("given_gains") else "tuned"}</td>'
                    f"<td>{E(st)}</td></tr>")
    return ['<section id="entrants"><h2>Published entrants</h2>',
            "<p>Controllers evaluated with <code>tools/evaluate.py --publish</code>, each beside the committed field at "
            f'its commit (<a href="{E(rel)}/README.md">the list</a>); not part of the verdict above.</p>',
            "<table><thead><tr><th>entrant</th><th>protocol</th><th>gains</th><th>standing per plant</th></tr></thead>"
            "<tbody>", *body, "</tbody></table>", "</section>"]


def page(fields, verdict_md, links_from, page_dir, figures_rel, styles, report_rel, extra_fields=(), figures=(),
         entrants=()):
    """The page's HTML. fields: the verdict's suites (the table); extra_fields: further suites shown
    scenario by scenario only (the paper's two); figures: [(file in figures_rel, caption)]."""
    out = ["<!DOCTYPE html>", '<html lang="en"><head><meta charset="utf-8">',
           '<meta name="viewport" content="width=device-width, initial-scale=1">',
           "<title>Wheeled-robot tracking benchmark: leaderboard</title>", f"<style>{STYLE}</style></head><body>",
           "<h1>Wheeled-robot tracking benchmark</h1>",
           f'<p class="sub">Every controller on held-out scenarios, both plants (the analytic model and MuJoCo contact '
           f'physics). The full report with every table and test: <a href="{E(report_rel)}">{E(report_rel)}</a>.</p>',
           '<section id="verdict"><h2>Verdict</h2>']
    out += [f"<p>{inline(line, links_from, page_dir)}</p>" for line in verdict_md]
    out += ["</section>", '<section id="leaderboard"><h2>Leaderboard</h2>',
            "<p>One row per suite, plant and controller; click a column's header to sort by it (again to reverse). "
            "Median and worst over the scenarios the controller completed; a failed run is counted, never averaged. "
            "Bold: the best of its suite and plant by mean rank.</p>", board(fields), "</section>",
            '<section id="depends"><h2>What the verdict depends on</h2>', depends(fields), "</section>", *entrants]
    figs = [figure(f"{figures_rel}/{f}", caption, page_dir) for f, caption in figures]
    if any(figs):
        out += ['<section id="figures"><h2>Scorecards</h2>'] + [f for f in figs if f] + ["</section>"]
    out.append('<section id="scenarios"><h2>Scenario by scenario</h2>')
    for i, fd in enumerate(list(fields) + list(extra_fields)):
        out.append(f"<h3>{E(fd['label'])}</h3>")
        for sc in sorted({k[0] for k in fd["runs"]}):
            out.append(scenario_block(fd, i, sc, styles, figures_rel, page_dir))
    out += ["</section>", '<footer><p>Written by <code>tools/report.py --page</code> from the runs; links marked '
            '<code>data-local</code> point into the runs folder, which <code>tools/run.sh</code> makes.</p></footer>',
            f"<script>{SCRIPT}</script>", "</body></html>"]
    return "\n".join(out) + "\n"
