#!/usr/bin/python3
"""Writes results/PERFORMANCE.md from one `wmr bench --json` run and a callgrind profile of the
MuJoCo closed loop, with the machine they were measured on. Every figure comes from them.

    /usr/bin/python3 tools/perf_report.py [--wmr build/wmr] [--no-profile]
"""
import argparse
import datetime
import json
import os
import platform
import re
import shutil
import subprocess
import tempfile

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))


def machine():
    cpu = "unknown"
    try:
        with open("/proc/cpuinfo") as f:
            m = re.search(r"model name\s*:\s*(.*)", f.read())
            cpu = m.group(1).strip() if m else cpu
    except OSError:
        pass
    mem = ""
    try:
        with open("/proc/meminfo") as f:
            kb = int(re.search(r"MemTotal:\s*(\d+)", f.read()).group(1))
            mem = f"{kb / 1048576:.0f} GiB"
    except (OSError, AttributeError):
        pass
    return f"{cpu}, {os.cpu_count()} cores, {mem}, {platform.system()} {platform.release()}"


def profile(wmr, tmp):
    """Inclusive instruction counts of the MuJoCo run of ahftsmc on the sine scenario (20 s, the run
    the bench's loop and whole-process figures time), with mujoco-testspeed's for the same steps."""
    if not shutil.which("valgrind") or not shutil.which("callgrind_annotate"):
        return None
    out = os.path.join(tmp, "cg.out")
    text = callgrind([wmr, "run", os.path.join(ROOT, "configs", "paper", "sine.yaml"), "--plant", "mujoco",
                      "--controller", "ahftsmc", "--out", os.path.join(tmp, "run"), "--force", "--quiet"], out, True)
    incl = lambda pattern: first_count(text, pattern)
    def incl_max(pattern):  # a libm function is listed once per source file it spans
        found = [int(line.split()[0].replace(",", "")) for line in text.splitlines() if re.search(pattern, line)]
        return max(found, default=0)
    libm = {f: incl_max(rf":(__)?{f}(_fma|_finite)?(@@?GLIBC[^ ]*)? \[") for f in LIBM}
    tree = subprocess.run(["callgrind_annotate", "--inclusive=yes", "--tree=calling", "--threshold=100", out], check=True,
                          capture_output=True, text=True).stdout
    own = {}  # the law's and the observer's own calls into libm
    for caller in (r"wmr::Ahftsmc::Compute\(", r"wmr::Ahftsmc::Adapt\(", r"wmr::Ftdo::Update\("):
        for f, c in libm_callees(tree, caller).items():
            own[f] = own.get(f, 0) + c
    return {"simulate": incl(r"wmr::Simulate\("), "mj_step": incl(r"\?\?\?:mj_step \["),
            "controller": incl(r"wmr::Ahftsmc::Compute\("), "observer": incl(r"wmr::Ftdo::Update\(") or 0,
            "csv": incl(r"wmr::CsvFileWriter::Rows\(") or 0, "libm": libm, "own_libm": own, "steps": 20000,
            "whole": whole_profile(text, tmp)}


def libm_callees(tree, caller):
    """Instructions of the libm functions `caller` calls directly (callgrind_annotate --tree=calling)."""
    out, inside = {}, False
    for line in tree.splitlines():
        if " *  " in line:
            inside = re.search(caller, line) is not None
        elif inside and " >   " in line:
            name = re.search(r":(?:__)?([a-z0-9]+?)(?:_fma|_finite|_compat)?(?:@@?GLIBC[^ ]*)? \(", line)
            if name and name.group(1) in LAW_LIBM:
                out[name.group(1)] = out.get(name.group(1), 0) + int(line.split()[0].replace(",", ""))
        elif not line.strip():
            inside = False
    return out


def callgrind(cmd, out, check=False):
    """Inclusive instruction counts of one process under callgrind (callgrind_annotate's text)."""
    subprocess.run(["valgrind", "--tool=callgrind", f"--callgrind-out-file={out}"] + cmd, check=check,
                   capture_output=True)
    return subprocess.run(["callgrind_annotate", "--inclusive=yes", "--threshold=100", out], check=True,
                          capture_output=True, text=True).stdout


def first_count(text, pattern):
    for line in text.splitlines():
        if re.search(pattern, line):
            return int(line.split()[0].replace(",", ""))
    return None


def whole_profile(ours, tmp):
    """Instructions of the whole `wmr run` (`ours`: its callgrind text) and of mujoco-testspeed for the
    same step count, split into what each spends in mj_step and around it."""
    testspeed = shutil.which("mujoco-testspeed")
    if not testspeed:
        return None
    theirs = callgrind([testspeed, os.path.join(ROOT, "models", "scene.xml"), "20000", "1", "0"],
                       os.path.join(tmp, "cg.testspeed"))
    get = lambda text, pat: first_count(text, pat) or 0
    return {"steps": 20000,
            "ours": {"total": get(ours, r"PROGRAM TOTALS"), "mj_step": get(ours, r"\?\?\?:mj_step \["),
                     "collision": get(ours, r"\?\?\?:mj_collision \["), "simulate": get(ours, r"wmr::Simulate\("),
                     "law": get(ours, r"wmr::Ahftsmc::Compute\("), "observer": get(ours, r"wmr::Ftdo::Update\("),
                     "csv": get(ours, r"wmr::CsvFileWriter::Rows\("), "compile": get(ours, r"wmr::CompileModelFiles\("),
                     "validate": get(ours, r"wmr::LoadScenarioFile\("), "plant": get(ours, r"wmr::MakePlant\("),
                     "write": get(ours, r"wmr::WriteRunFiles\(")},
            "theirs": {"total": get(theirs, r"PROGRAM TOTALS"), "mj_step": get(theirs, r"\?\?\?:mj_step \["),
                       "collision": get(theirs, r"\?\?\?:mj_collision \["), "compile": get(theirs, r"\?\?\?:mj_loadXML \[")}}


# the transcendental functions of the control laws and the observer, as callgrind names them
LIBM = ["pow", "cosh", "tanh", "cbrt", "hypot", "sincos", "exp", "log"]
# as they appear under the law and the observer (drem: remainder, the angle wrap)
LAW_LIBM = LIBM + ["drem", "remainder", "atan2", "sin", "cos"]


def measure(wmr, no_profile):
    """The bench figures (`wmr bench --json`) and the callgrind profile (None if skipped)."""
    load = os.getloadavg()[0]  # what else the machine was doing as the measurement began
    with tempfile.TemporaryDirectory() as tmp:
        js = os.path.join(tmp, "bench.json")
        subprocess.run([wmr, "bench", "--json", js], check=True, stdout=subprocess.DEVNULL)
        with open(js) as f:
            bench = json.load(f)
        bench["load"] = load
        prof = None if no_profile else profile(wmr, tmp)
    return bench, prof


def table(bench):
    """The heading, the machine and every figure of the bench."""
    L = []
    w = L.append
    w("# Performance")
    w("")
    load = f" (load average {bench['load']:.2f} as it began)" if "load" in bench else ""
    w(f"Measured {datetime.date.today().isoformat()} on: {machine()}{load}.")
    w("Reproduce: `/usr/bin/python3 tools/perf_report.py` (runs `build/wmr bench --json` and a callgrind")
    w("profile), or `build/wmr bench` for the table alone. Paired figures are interleaved in one process and")
    w("each is the median over repetitions; these machines are noisy, so read ratios, not absolute times,")
    w("and expect a few % between runs.")
    w("")
    w("| figure | value | unit | target | | how |")
    w("|---|---|---|---|---|---|")
    for f in bench["figures"]:
        v = f["value"]
        vs = "n/a" if v is None else (f"{v:.0f}" if abs(v) >= 100 else f"{v:.3g}")
        tgt = "" if "target" not in f else f"{'>=' if f.get('higher_is_better', True) else '<='} {f['target']:g}"
        met = "" if "target" not in f else ("n/a" if f.get("met") is None else ("met" if f["met"] else "**missed**"))
        w(f"| {f['name']} | {vs} | {f['unit']} | {tgt} | {met} | {f['note']} |")
    w("")
    return L


def mujoco_target(get, prof):
    """The closed loop against bare mj_step, with the profile's breakdown."""
    L = []
    w = L.append
    r = get("MuJoCo full loop / bare")
    r2 = get("MuJoCo full loop, control every 2 ms")
    w(f"- **MuJoCo closed loop / bare mj_step: {r['value']:.3f}** (target 0.95, {'met' if r['met'] else 'missed'}).")
    w("  The bare loop replays the full run's own per-step torques and disturbance wrench from the same state,")
    w("  so both do the same contact and solver work and the difference is the project's loop.")
    if prof and prof["simulate"] and prof["mj_step"] and prof["controller"]:
        L.extend(loop_profile(prof, r))
    if r2 and r2["value"] is not None:
        w("  The paper scenarios run the controller and observer at every 1 ms physics step; at a 2 ms control")
        if r2["value"] > r["value"]:
            w(f"  period the same loop reaches {r2['value']:.3f}. The gap is the control law's own arithmetic at the")
            w("  paper's rate, not overhead around it (no allocation, I/O or formatting per step: `alloc_tests`).")
        else:
            w(f"  period the loop reaches only {r2['value']:.3f} of the 1 ms run's bare replay: with these gains the 2 ms")
            w("  run is another trajectory with other contact and solver work, so it does not isolate the law's cost;")
            w("  the profile above does (no allocation, I/O or formatting per step: `alloc_tests`).")
    return L


def loop_profile(prof, r):
    """The loop's profile per physics step, and whether 0.95 could be reached by a last-bits rewrite of
    the law: every per-step figure rounded once, the rest derived from the rounded values."""
    L = []
    w = L.append
    n = prof["steps"]
    per = lambda x: round(x / n)
    step, law, obs, csv = per(prof["mj_step"]), per(prof["controller"]), per(prof["observer"]), per(prof["csv"])
    loop = per(prof["simulate"]) - step  # all but mj_step
    rest = loop - csv  # what the bench's loop does beside mj_step (it keeps its rows unformatted)
    other = rest - law - obs
    w(f"  Profile (callgrind, instructions, the bench's 20 s run = {n} steps): mj_step {step} per step, the rest of the")
    w(f"  loop {loop} per step ({100 * loop / (step + loop):.1f} %; instruction ratio {step / (step + loop):.3f}). Of that, the")
    w(f"  AHFTSMC law is {law} ({100 * law / loop:.0f} %), the FTDO {obs} ({100 * obs / loop:.0f} %) and writing the time series")
    w(f"  (CSV rows every 10 ms, formatted) {csv} ({100 * csv / loop:.0f} %); the bench's loop keeps its rows in memory")
    w(f"  instead: without the CSV the loop takes {rest} beside mj_step, instruction ratio {step / (step + rest):.3f}, against")
    w(f"  the measured wall-time ratio {r['value']:.3f}.")
    calls = ", ".join(f"`{f}` {per(c)}" for f, c in sorted(prof["libm"].items(), key=lambda x: -x[1]) if c >= n)
    w(f"  The mathematical library in the whole process (MuJoCo's own calls included), per step: {calls}. In")
    w("  the law `pow` is the fractional powers |e|^(alpha-1), |e|^(beta-1) of the fast-terminal surfaces, `cosh` the")
    w("  adaptive gradients, `tanh` the switching (each value computed once, shared by the law and its adaptation);")
    w("  `cbrt` is the FTDO's (Lq's powers computed once per observer), `sincos` the model terms.")
    own = {f: per(c) for f, c in (prof.get("own_libm") or {}).items()}
    if not own:
        return L
    room = round(step * (1 / 0.95 - 1)) - other  # for the law and the FTDO together, the rest as it is
    fn = sum(own.values())
    arith = law + obs - fn
    kept = sum(own.get(f, 0) for f in ("tanh", "cbrt", "sincos", "hypot", "drem"))
    cut = sum(own.get(f, 0) for f in ("pow", "cosh"))
    listed = ", ".join(f"`{f}` {c}" for f, c in sorted(own.items(), key=lambda x: -x[1]))
    w(f"  For 0.95 in instructions, with the rest of the loop as it is ({other} per step: the reference, the scenario's")
    w(f"  disturbance, sensing, the plant's per-step checks, the metrics), the law and the FTDO could take {room} per step")
    w(f"  together; they take {law + obs}, {law + obs - room} too many: {fn} in their own calls into the mathematical library")
    w(f"  ({listed}) and {arith} in their own arithmetic.")
    if not r["met"] and law + obs - room > cut:
        w("  A rewrite that changes only the last bits of the results (one log and two exp for an axis's two powers,")
        w(f"  sech^2 from the tanh already computed) reaches `pow` and `cosh`, {cut} per step: even if it removed them")
        w(f"  entirely, {law + obs - room - cut} too many would remain, the functions each value needs once (`tanh`, `cbrt`,")
        w(f"  `sincos`, `hypot`, `drem`: {kept}) and the laws' arithmetic. Reaching 0.95 would take cheaper versions of those")
        w("  functions, whose results differ beyond the last bits, or a smaller rest of the loop: neither made, and no")
        w("  run's numbers changed.")
    return L


def whole_process_profile(wh, wall_ratio):
    """Where the whole process's instructions go, ours against testspeed's, and the ratio a process doing
    nothing but our run's physics would reach."""
    if not wh or not wh["ours"]["mj_step"] or not wh["theirs"]["mj_step"]:
        return []
    L = []
    w = L.append
    n, o, t = wh["steps"], wh["ours"], wh["theirs"]
    M = lambda x: f"{x / 1e6:.0f} M"
    t_rest = t["total"] - t["mj_step"]
    loop = o["simulate"] - o["mj_step"]
    rest_loop = loop - o["law"] - o["observer"] - o["csv"]
    outside = o["total"] - o["simulate"]
    ceiling = t["total"] / (o["mj_step"] + t_rest)
    room = t["total"] / 0.90 - o["mj_step"] - t_rest
    w(f"  Profile (callgrind, instructions, the same two commands): testspeed {M(t['total'])}, of which mj_step")
    w(f"  {M(t['mj_step'])} ({t['mj_step'] / n:.0f} per step) and {M(t_rest)} around it (its model compile {M(t['compile'])});")
    w(f"  `wmr run` {M(o['total'])}, of which mj_step {M(o['mj_step'])} ({o['mj_step'] / n:.0f} per step), the law {M(o['law'])},")
    w(f"  the FTDO {M(o['observer'])}, the time series' CSV {M(o['csv'])}, the rest of the loop {M(rest_loop)}, and")
    w(f"  {M(outside)} outside the loop (loading and validating the scenario {M(o['validate'])}, the model's compile")
    w(f"  {M(o['compile'])} among it; the run's plant {M(o['plant'])}; the run directory {M(o['write'])}). Instruction ratio")
    w(f"  {t['total'] / o['total']:.3f}, wall {wall_ratio:.3f}.")
    gap = o["total"] - t["total"]
    excess = o["mj_step"] - t["mj_step"]
    w(f"  Of the {M(gap)} more that `wmr run` executes, {M(excess)} ({100 * excess / gap:.0f} %) is mj_step doing more: testspeed's")
    w(f"  robot rests on the floor with no control input, ours drives the sine (mj_collision {o['collision'] / n:.0f} per step")
    w(f"  against {t['collision'] / n:.0f}; our mj_step also runs the control callback). The rest is ours: the law, the")
    w("  observer, the log, validation and output.")
    w("  In instructions, a process doing nothing but our run's mj_step after testspeed's own start-up would reach")
    w(f"  {ceiling:.3f}; for 0.90 everything else (the law, the observer, the reference, the log, validation and output)")
    if room < o["law"] + o["observer"]:
        w(f"  would have to fit in {M(room)}, while the law and the FTDO alone take {M(o['law'] + o['observer'])}: with the")
        w("  controller under test in the loop the target cannot be met against a robot that stands still.")
    else:
        w(f"  would have to fit in {M(room)}.")
    w("  The like-for-like figure is the loop's (above): the same physics replayed bare.")
    return L


def other_targets(get, bench, prof):
    """Rendering against MuJoCo's sample, and the compare speed-up."""
    L = []
    w = L.append
    rr = get("rendering, ours (encoded)")
    rn = get("rendering, ours (not encoded)")
    if rr and rr["value"] is not None:
        w(f"- **Rendering, ours / MuJoCo's record sample: {rr['value']:.3f}** (target above 1.0,"
          f" {'met' if rr['met'] else 'missed'}). Like for like: the same model, 640x480 buffer, no shadows,")
        w("  reflections or multisampling, no depth readback; the sample writes raw RGB to /dev/null while we")
        w("  encode H.264 through ffmpeg.")
        if rn and rn["value"] is not None:
            w(f"  With the encoder's output discarded our renderer runs at {rn['value']:.2f}x the sample. Frames reach")
            w("  ffmpeg from a writer thread with a queue of three frames, so rendering, the readback and encoding")
            w("  overlap" + ("." if rr["met"] else "; what remains is the H.264 encoding itself, which the sample does not do"))
            if not rr["met"]:
                w("  (it writes raw frames), on the same two cores as llvmpipe's rasteriser threads.")
        presets = [f for f in bench["figures"] if f["name"].startswith("x264 ") and "encoding alone" in f["name"]]
        preset = lambda f: f["name"].split()[1].rstrip(",")
        size = lambda name: next((f for f in bench["figures"] if f["name"].startswith(f"x264 {name}") and "file size" in f["name"]), None)
        used = next((f for f in presets if "(in use)" in f["name"]), None)
        if used:
            others = ", ".join(f"`{preset(f)}` {f['value']:.0f}" for f in presets if f is not used)
            us = size(preset(used))
            w(f"  x264 presets on the same frames (table): `{preset(used)}` is in use, encoding alone at {used['value']:.0f} frames/s")
            w(f"  ({others})" + (f", {us['value']:.0f} kB per video second; the others' file sizes are beside them in the" if us else
                                 "; their file sizes are in the"))
            w("  table (docs/video-and-viewer.md: a smaller file by encoding again)." +
              (" No preset encodes with less work." if used["value"] >= max(f["value"] for f in presets) else ""))
    wp = get("whole process, mujoco-testspeed / wmr run")
    if wp and wp["value"] is not None:
        ts, wr, an = get("whole process, mujoco-testspeed"), get("whole process, wmr run sine mujoco"), get("whole process, wmr run sine analytic")
        w(f"- **Whole process, mujoco-testspeed / `wmr run`: {wp['value']:.3f}** (target 0.90, {'met' if wp['met'] else 'missed'}):")
        w(f"  {ts['value']:.3f} s for MuJoCo's sample ({ts['note']}) against {wr['value']:.3f} s for the")
        w("  sine scenario on MuJoCo with ahftsmc, both timed from outside as a user times them, model load, start-up")
        w(f"  and (ours) the written run directory included. The analytic run ({an['note']}) takes {an['value']:.3f} s.")
        L.extend(whole_process_profile(prof and prof.get("whole"), wp["value"]))
    m1, m10, mr = get("peak RSS, wmr run sine mujoco"), get("peak RSS, wmr run sine mujoco, 10x"), get("peak RSS, 10x")
    if mr and m1 and m10:
        w(f"- **Peak memory, 10x the run length / 1x: {mr['value']:.3f}** (target at most 1.2, {'met' if mr['met'] else 'missed'}):")
        w(f"  {m1['value']:.1f} MB for `{m1['name'].split(', ', 1)[1]}` ({m1['note']}), {m10['value']:.1f} MB for {m10['note'].split(',')[0]} (peak")
        w("  resident set of the child process); the time series streams to disk in chunks.")
    sw = get("sweep throughput")
    if sw:
        w(f"- **Sweep throughput: {sw['value']:.2f}x** the single-run rate ({sw['note']}; {'met' if sw['met'] else 'missed'}).")
        w("  Every draw is checked against the model before anything runs (a configuration error is never a failed")
        w("  run); the checks run on the sweep's jobs, as the runs do.")
    sr, sp, st = get("sweep run / its closed loop"), get("sweep run, --jobs 1"), get("sweep run / mujoco-testspeed")
    sl = get("sweep run, closed loop of the same draws")
    if sr and sp and sl and sr["value"] is not None:
        w(f"- **A sweep run / its closed loop: {sr['value']:.2f}** (target at most 1.1, {'met' if sr['met'] else 'missed'}):")
        w(f"  {sp['value']:.3f} s of wall time per run with one job ({sp['note']}), against {sl['value']:.3f} s for the")
        w(f"  closed loops of {sr['note']} (a drawn run's contact work is its own).")
        if st and st["value"] is not None:
            w(f"  Against mujoco-testspeed's whole process for the same steps ({st['note']}): {st['value']:.2f}.")
    vr, vm = get("video run (README's command), whole"), get("video run (README's command), peak")
    if vr and vm:
        w(f"- **The README's video command: {vr['value']:.1f} frames/s** of wall time ({vr['note']}); peak memory")
        v2, vr2 = get("video run, twice as long"), get("video run peak RSS, 2x")
        if v2 and vr2:
            w(f"  {vm['value']:.0f} MB ({vm['note']}), {v2['value']:.0f} MB for a run twice as long: {vr2['value']:.3f} (target at most")
            w(f"  1.2, {'met' if vr2['met'] else 'missed'}); {vr2['note']} from a queue of three, each the video's size.")
        else:
            w(f"  {vm['value']:.0f} MB ({vm['note']}).")
    pr, pf, pn = get("progress update / one sweep run"), get("progress update / one rendered frame"), get("progress update, live")
    if pr and pf and pn:
        w(f"- **Progress lines: {pr['value']:.2g} % of a sweep run, {pf['value']:.2g} % of a rendered frame** (target at most")
        w(f"  0.01 % each, {'met' if pr['met'] and pf['met'] else 'missed'}): one update (an atomic add and a clock read, the line redrawn at")
        w(f"  most ten times a second) takes {pn['value']:.0f} ns, once per finished run or frame.")
    s = get("compare speed-up")
    w(f"- **compare speed-up: {s['value']:.2f}x** ({s['note']}; {'met' if s['met'] else 'missed'}). The 16 runs are")
    w("  independent; what remains is the uneven length of the runs (a MuJoCo run is several analytic")
    w("  runs long, so the last one can leave a core idle) and the machine's noise.")
    return L


MICROBENCH = ["", "## Microbenchmarks", "",
              "`build/bench/wmr_microbench` (Google Benchmark) times the control laws, the FTDO and one step of each",
              "plant in isolation: `build/bench/wmr_microbench --benchmark_repetitions=5 --benchmark_report_aggregates_only=true`.",
              ""]


def report_text(bench, prof):
    figs = {f["name"]: f for f in bench["figures"]}
    get = lambda prefix: next((f for n, f in figs.items() if n.startswith(prefix)), None)
    return "\n".join(table(bench) + ["## Targets", ""] + mujoco_target(get, prof) + other_targets(get, bench, prof) + MICROBENCH)


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--wmr", default=os.path.join(ROOT, "build", "wmr"))
    ap.add_argument("--no-profile", action="store_true")
    ap.add_argument("--out", default=os.path.join(ROOT, "results", "PERFORMANCE.md"))
    a = ap.parse_args()
    text = report_text(*measure(a.wmr, a.no_profile))
    os.makedirs(os.path.dirname(a.out), exist_ok=True)
    with open(a.out + ".tmp", "w") as f:
        f.write(text)
    os.replace(a.out + ".tmp", a.out)
    print(f"perf_report: wrote {os.path.relpath(a.out, ROOT)}")


if __name__ == "__main__":
    main()
