#!/usr/bin/python3
"""Regenerates results/ahftsmc.md: the proposed controller on the paper's two scenarios
(analytic plant) beside the paper's published indices, the FTDO/adaptation ablation, the
lateral-guidance extension and a learning-rate sweep. Every number and conclusion is computed
from runs made here (thresholds in tools/report_lib.py); configuration values are read from
each run's scenario.yaml.

    /usr/bin/python3 tools/report_ahftsmc.py --out results/ahftsmc.md [--wmr build/wmr] [--force]
        [--runs results/runs/ahftsmc-report]
"""
import argparse
import csv
import json
import math
import os
import subprocess
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import report_lib as L  # noqa: E402
import tool_output as O  # noqa: E402
import wmr_list  # noqa: E402

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
AXES = L.AXES
C = "ahftsmc"  # by design: this report is about the paper's proposed controller
# Published indices of the proposed controller (the paper's Tables 3-4); settling times
# did not survive extraction.
PAPER = {"line": {"rmse": (0.151, 0.095, 0.059), "ise": (0.456, 0.180, 0.109)},
         "sine": {"rmse": (0.266, 0.189, 0.124), "ise": (0.471, 0.265, 0.214)}}
EXT = [f"controllers.{C}.second_layer.heading_aligned=true", "guidance.lateral_gain=2"]
RATES = (0.5, 5, 50, 500)
JACOBIANS = ("difference", "model")
PERSIST = 0.9      # an offset "does not decay" if its last-2-s mean is >= 90 % of the 2 s before
TAIL = 2.0         # s, the tail over which the final offset is averaged


# ---------------------------------------------------------------- pure

def cells(m, key, src="axes"):
    ax = m["axes"] if src == "axes" else L.window_axes(m)
    return " / ".join(L.fmt(ax[a][key]) for a in AXES) if ax else "n/a"


def sw_note(runs):
    return L.switching_note([(C, r["scn"]) for r in runs])


def structure_text(base_scn, ext_scn):
    sl = lambda s: L.get(s, f"controllers.{C}.second_layer")
    b, e = sl(base_scn), sl(ext_scn)
    return (f"\"paper structure\" is section 2.2 as published (constant second-layer weights eta1 = "
            f"{L.fmt(b['eta1'])}, eta2 = {L.fmt(b['eta2'])}, heading_aligned {str(b['heading_aligned']).lower()}, "
            f"guidance.lateral_gain {L.fmt(L.get(base_scn, 'guidance.lateral_gain'))}); \"guidance extension\" has "
            f"heading_aligned {str(e['heading_aligned']).lower()} and the lateral-error guidance of "
            f"`src/core/guidance.h` with guidance.lateral_gain = {L.fmt(L.get(ext_scn, 'guidance.lateral_gain'))} /m, "
            f"which are not in the paper.")


def paper_discussion(base):
    out = []
    for sc in ("line", "sine"):
        out.append(f"{sc}: " + L.paper_statements(base[sc]["m"]["axes"], PAPER[sc]["rmse"]))
    return ("- **Against the paper's published RMSE** (paper structure, analytic plant): " + "; ".join(out)
            + f". \"Within a factor\" is used up to {L.CLOSE_FACTOR:g}x. The robot parameters (Table 1), the initial "
            "pose, the run length, the disturbance timing of scenario 1 and most gains (Table 2) are not published, "
            "so the runs do not reproduce the paper's setting (configs/README.md and the configs' headers give the choices made).")


def offset_discussion(base_scn, offsets):
    """offsets: {(sc, tag): (mean |e| over the last TAIL s, over the TAIL s before)}."""
    sl = L.get(base_scn, f"controllers.{C}.second_layer")
    parts, persist = [], []
    for sc in ("line", "sine"):
        p, g = offsets[(sc, "paper")], offsets[(sc, "guidance")]
        fl = L.TIE_ABS["m"]  # below it an offset is zero in practice: the ratio is taken to the floor
        below = f", to below the {L.fmt(fl)} m floor" if g[0] < fl else ""
        parts.append(f"{sc} {p[0]:.3g} m with the paper's structure, {g[0]:.2g} m with the guidance extension "
                     f"({L.change_phrase(L.ratio(max(g[0], fl), max(p[0], fl)), 'it')}{below})")
        r = L.ratio(p[0], p[1])
        persist.append(f"{sc} {100 * r:.0f} %" if r is not None else f"{sc} n/a")
    every = all(L.ratio(offsets[(sc, 'paper')][0], offsets[(sc, 'paper')][1]) is not None
                and L.ratio(offsets[(sc, 'paper')][0], offsets[(sc, 'paper')][1]) >= PERSIST for sc in ("line", "sine"))
    return (f"- **Final position offset.** Mean position error over the last {TAIL:g} s: " + "; ".join(parts) + ". "
            f"With the paper's structure the last {TAIL:g} s mean is " + ", ".join(persist)
            + f" of the {TAIL:g} s before: " + (f"it does not decay (>= {L.pct(PERSIST)} in both scenarios)." if every
                                                else f"it is not persistent in both scenarios (threshold {L.pct(PERSIST)}).")
            + f" (Analysis of the law, not a measurement: with constant weights eta1 = {L.fmt(sl['eta1'])}, eta2 = "
            f"{L.fmt(sl['eta2'])} the second-layer surface s1 = eta1 sigma_x + eta2 sigma_y constrains one combination "
            "of the two position errors, so an error with c1 e_x eta1 + c4 e_y eta2 = 0 is not seen by it.)")


def ftdo_discussion(abl, obs_worst_nominal, obs_gain, mass_scale, t_after):
    parts = []
    for sc in ("line", "sine"):
        for st in ("paper", "guidance"):
            on, off = L.window_axes(abl[(sc, st, True, True)]["m"]), L.window_axes(abl[(sc, st, False, True)]["m"])
            if on and off:
                parts.append(f"{sc}/{st}: " + ", ".join(
                    f"{a} {L.change_phrase(L.ratio(on[a]['rmse'], off[a]['rmse']), 'it')}" for a in ("x", "y")))
    return ("- **FTDO on against off** (adaptation on), window RMSE from the disturbance onset, on / off: "
            + "; ".join(parts) + f". The estimate follows the disturbance that acts (`dhat_*` against `dx_eff`, "
            f"`dy_eff` in timeseries.csv) within {obs_worst_nominal:.2g} m/s^2 after t = {t_after:g} s on the sine "
            f"scenario without parametric error; with mass scale {L.fmt(mass_scale)} its least-squares gain on the acting "
            f"disturbance is {obs_gain:.3g}, {L.relative_phrase(obs_gain, mass_scale)} the mass ratio.")


def line_disturbance_discussion(line_scn, absorb):
    """absorb: (max |d| injected, max |d_eff| acting) over the line run, exact constraint."""
    d = {x["axis"]: x.get("value", 0.0) for x in line_scn.get("disturbances") or [] if x.get("type") == "constant"}
    dx, dy = d.get("x", 0.0), d.get("y", 0.0)
    vx, vy = L.get(line_scn, "reference.vx"), L.get(line_scn, "reference.vy")
    mag, sp = math.hypot(dx, dy), math.hypot(vx, vy)
    along = abs(dx * vx + dy * vy) / (mag * sp) if mag and sp else 0.0
    s = (f"- **The line scenario's disturbance and the path** (scenario.yaml): d = [{L.fmt(dx)}, {L.fmt(dy)}] m/s^2, "
         f"path direction [{L.fmt(vx)}, {L.fmt(vy)}] m/s: its along-path component is {100 * along:.3g} % of its "
         f"magnitude. Under the `exact` constraint the largest acting disturbance is {absorb[1]:.3g} m/s^2 against "
         f"{absorb[0]:.3g} injected ({100 * (1 - absorb[1] / absorb[0]):.3g} % absorbed by the wheels).")
    if along <= L.NEGLIGIBLE:
        s += (f" With an along-path part under {L.pct(L.NEGLIGIBLE)}, the line's window indices do not measure "
              "the rejection of an along-path disturbance.")
    return s


def adaptation_discussion(abl, rates, tuned_rate):
    whole = [L.ratio(abl[(sc, st, True, True)]["m"]["axes"][a]["rmse"], abl[(sc, st, True, False)]["m"]["axes"][a]["rmse"])
             for sc in ("line", "sine") for st in ("paper", "guidance") for a in AXES]
    win = [L.ratio(L.window_axes(abl[(sc, st, True, True)]["m"])[a]["rmse"], L.window_axes(abl[(sc, st, True, False)]["m"])[a]["rmse"])
           for sc in ("line", "sine") for st in ("paper", "guidance") for a in ("x", "y")
           if L.window_axes(abl[(sc, st, True, True)]["m"]) and L.window_axes(abl[(sc, st, True, False)]["m"])]
    ftdo = [L.ratio(L.window_axes(abl[(sc, st, True, ad)]["m"])[a]["rmse"], L.window_axes(abl[(sc, st, False, ad)]["m"])[a]["rmse"])
            for sc in ("line", "sine") for st in ("paper", "guidance") for ad in (True, False) for a in ("x", "y")
            if L.window_axes(abl[(sc, st, True, ad)]["m"]) and L.window_axes(abl[(sc, st, False, ad)]["m"])]
    mw, mn, mf = L.max_change(whole), L.max_change(win), L.max_factor(ftdo)
    verdict = ("within" if mw <= 100 * L.NEGLIGIBLE else "beyond") + f" the {L.pct(L.NEGLIGIBLE)} threshold"
    best = min(rates, key=lambda k: (L.index(rates[k]["m"], "primary"), k))
    bw = L.index(rates[best]["m"], "primary")
    tw = L.index(abl[("sine", "guidance", True, True)]["m"], "primary")
    return (f"- **Adaptation on against off** at the tuned rate omega = {L.fmt(tuned_rate)} (scenario.yaml): it changes "
            f"every whole-run RMSE by at most {mw:.2g} % ({verdict}) and the window RMSE x, y by at most {mn:.2g} %; "
            f"switching the FTDO on or off changes the window RMSE x, y by up to a factor {L.xf(mf)}. In the learning-rate sweep "
            f"(sine, guidance) the lowest primary index is at omega = {L.fmt(best[0])} ({best[1]} Jacobian): "
            f"{bw:.3g} against {tw:.3g} at the tuned rate ({L.change_phrase(L.ratio(bw, tw), 'it')}).")


def build(d):
    """d: everything collected (see collect). Returns the report text."""
    base, ext, abl, rates = d["base"], d["ext"], d["abl"], d["rates"]
    bs = base["sine"]["scn"]
    out = ["# AHFTSMC on the analytic plant: our indices beside the paper's", "",
           "Generated by `/usr/bin/python3 tools/report_ahftsmc.py` (part of `tools/run.sh`); every number and",
           "conclusion below is computed from a run made by that command (thresholds in `tools/report_lib.py`).",
           "Runs: `results/runs/ahftsmc-report/` (git-ignored). Scenarios: `configs/paper/line.yaml`,",
           "`configs/paper/sine.yaml` (their headers list the choices the paper leaves open). Gains: the tuned ones",
           "in those files (configs/TUNING.md). Only the paper's published indices are typed in, labelled as such.", "",
           "## The paper's two scenarios", "",
           "| scenario | variant | switching | settling x / y / theta [s] | RMSE x / y / theta | ISE x / y / theta |",
           "|---|---|---|---|---|---|"]
    for sc in ("line", "sine"):
        p = PAPER[sc]
        out.append(f"| {sc} | paper (published) | not published | not available | {' / '.join(map(str, p['rmse']))} | "
                   f"{' / '.join(map(str, p['ise']))} |")
        for name, r in (("ours, paper structure", base[sc]), ("ours + guidance extension", ext[sc])):
            out.append(f"| {sc} | {name} | {L.switching(r['scn'], C)} | {cells(r['m'], 'settling_time')} | "
                       f"{cells(r['m'], 'rmse')} | {cells(r['m'], 'ise')} |")
    band = L.get(bs, "metrics.settling_band")
    out += ["", f"Units: m and rad; ISE in m^2 s and rad^2 s over the {L.fmt(L.get(bs, 'time.duration'))} s run; "
            f"settling band {L.fmt(band['x'])} m / {L.fmt(band['theta'])} rad, strict definition (configs/README.md). "
            + structure_text(bs, ext["sine"]["scn"]) + " " + sw_note(list(base.values()) + list(ext.values())), ""]
    starts = {sc: abl[(sc, "paper", True, True)]["m"]["window"]["start"] for sc in ("line", "sine")
              if abl[(sc, "paper", True, True)]["m"].get("window")}
    out += ["## Ablation: FTDO and adaptation", "",
            "RMSE over the whole run and over the window from the disturbance onset ("
            + ", ".join(f"{sc}: t >= {L.fmt(t)} s" for sc, t in starts.items())
            + "), which isolates disturbance rejection from the start-up transient. " + sw_note(abl.values()), "",
            "| scenario | structure | FTDO | adaptation | RMSE x / y / theta | window RMSE x / y / theta |",
            "|---|---|---|---|---|---|"]
    for (sc, st, obs, ad), r in abl.items():
        out.append(f"| {sc} | {st} | {'on' if obs else 'off'} | {'on' if ad else 'off'} | {cells(r['m'], 'rmse')} | "
                   f"{cells(r['m'], 'rmse', 'window')} |")
    out += ["", "## Learning rate omega (sine scenario, guidance extension)", "", sw_note(rates.values()), "",
            "| omega | Jacobian | primary [m] | RMSE x / y / theta | window RMSE x / y / theta | chattering [N m/s] |",
            "|---|---|---|---|---|---|"]
    for (rate, jac), r in rates.items():
        out.append(f"| {L.fmt(rate)} | {jac} | {L.fmt(L.index(r['m'], 'primary'))} | {cells(r['m'], 'rmse')} | "
                   f"{cells(r['m'], 'rmse', 'window')} | {r['m']['chattering']:.3g} |")
    out += ["", f"Primary index: the benchmark's ({L.primary_info(next(iter(rates.values()))['m'])['name']}, "
            "docs/benchmark.md)."]
    out += ["", "## Discussion", "",
            paper_discussion(base),
            offset_discussion(bs, d["offsets"]),
            ftdo_discussion(abl, d["obs_worst_nominal"], d["obs_gain"], L.get(bs, "uncertainty.mass_scale"), d["t_after"]),
            line_disturbance_discussion(base["line"]["scn"], d["absorb"]),
            adaptation_discussion(abl, rates, L.get(ext["sine"]["scn"], f"controllers.{C}.adaptation.rate")), ""]
    return "\n".join(out)


# ---------------------------------------------------------------- runs and time series

def run(wmr, runs, scenario, tag, sets):
    out = os.path.join(runs, f"{scenario}-{tag}")
    cmd = [wmr, "run", os.path.join(ROOT, "configs", "paper", scenario + ".yaml"), "--controller", C,
           "--plant", "analytic", "--out", out, "--force", "--quiet"]
    for s in sets:
        cmd += ["--set", s]
    res = subprocess.run(cmd, capture_output=True, text=True)
    if res.returncode != 0:
        sys.exit(f"report: {' '.join(cmd)} failed ({res.returncode}):\n{res.stderr}")
    with open(os.path.join(out, "metrics.json")) as f:
        m = json.load(f)
    return {"m": m, "scn": L.load_yaml(os.path.join(out, "scenario.yaml")), "dir": out}


def rows(d):
    with open(os.path.join(d, "timeseries.csv")) as f:
        return [{k: float(v) for k, v in r.items()} for r in csv.DictReader(f)]


def observer_error(ts, t_after):
    """Worst |dhat - d_eff| after t_after, and the least-squares gain of dhat on d_eff."""
    rs = [r for r in ts if r["t"] > t_after]
    worst = max(max(abs(r["dhat_x"] - r["dx_eff"]), abs(r["dhat_y"] - r["dy_eff"])) for r in rs)
    num = sum(r["dhat_x"] * r["dx_eff"] + r["dhat_y"] * r["dy_eff"] for r in rs)
    den = sum(r["dx_eff"] ** 2 + r["dy_eff"] ** 2 for r in rs)
    return worst, num / den


def final_offset(ts):
    """Mean |(ex, ey)| over the last TAIL s and over the TAIL s before."""
    t_end = ts[-1]["t"]
    mean = lambda rs: sum(math.hypot(r["ex"], r["ey"]) for r in rs) / len(rs)
    return (mean([r for r in ts if r["t"] >= t_end - TAIL]),
            mean([r for r in ts if t_end - 2 * TAIL <= r["t"] < t_end - TAIL]))


def collect(wmr, runs):
    d = {"base": {sc: run(wmr, runs, sc, "paper", []) for sc in ("line", "sine")},
         "ext": {sc: run(wmr, runs, sc, "guidance", EXT) for sc in ("line", "sine")}, "abl": {}, "rates": {}}
    for sc in ("line", "sine"):
        for st, sets in (("paper", []), ("guidance", EXT)):
            for obs in (True, False):
                for ad in (True, False):
                    d["abl"][(sc, st, obs, ad)] = run(wmr, runs, sc, f"{st}-obs{int(obs)}-adapt{int(ad)}", sets + [
                        f"controllers.{C}.use_observer={str(obs).lower()}",
                        f"controllers.{C}.adaptation.enabled={str(ad).lower()}"])
    for rate in RATES:
        for jac in JACOBIANS:
            d["rates"][(rate, jac)] = run(wmr, runs, "sine", f"rate{rate}-{jac}", EXT + [
                f"controllers.{C}.adaptation.rate={rate}", f"controllers.{C}.adaptation.jacobian={jac}"])
    nominal = run(wmr, runs, "sine", "nominal", ["uncertainty.mass_scale=1", "uncertainty.inertia_scale=1"])
    # one second after the onset: the observer's finite-time transient is over
    d["t_after"] = d["base"]["sine"]["m"]["window"]["start"] + 1.0
    d["obs_worst_nominal"], _ = observer_error(rows(nominal["dir"]), d["t_after"])
    _, d["obs_gain"] = observer_error(rows(d["base"]["sine"]["dir"]), d["t_after"])
    d["offsets"] = {(sc, tag): final_offset(rows(r[sc]["dir"])) for sc in ("line", "sine")
                    for tag, r in (("paper", d["base"]), ("guidance", d["ext"]))}
    lt = rows(d["base"]["line"]["dir"])
    d["absorb"] = (max(math.hypot(r["dx"], r["dy"]) for r in lt), max(math.hypot(r["dx_eff"], r["dy_eff"]) for r in lt))
    return d


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    wmr_list.add_argument(ap)
    ap.add_argument("--out", required=True, help="the page to write, e.g. results/ahftsmc.md")
    ap.add_argument("--runs", help="where its runs go (default: runs/ahftsmc-report beside --out)")
    O.add_force(ap)
    a = ap.parse_args()
    a.runs = a.runs or os.path.join(os.path.dirname(os.path.abspath(a.out)), "runs", "ahftsmc-report")
    out = O.output_file("report_ahftsmc", a.out, a.force, a.wmr)
    lst = wmr_list.load(a.wmr)
    wmr_list.entry(lst, C)  # fails loudly if wmr no longer has the controller
    L.set_controllers(wmr_list.controllers(lst))
    L.write_atomic(out, build(collect(a.wmr, a.runs)))
    print(f"report: wrote {a.out}")


if __name__ == "__main__":
    main()
