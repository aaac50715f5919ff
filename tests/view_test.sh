#!/usr/bin/env bash
# `wmr view` under Xvfb: the scripted screenshot (--screenshot FILE --at T) is close to the
# offscreen video's frame at T (GLX and OSMesa rasterise apart, the MP4 is lossy: close, and
# much closer than to the first frame), shows the reference path and the overlay;
# a replay of a run directory matches its timeseries.csv and reports a doctored one; no
# display is exit 2 pointing at --video, stopping even a long run long before its end; an existing screenshot is not
# replaced without --force, and --force needs --screenshot; a run ending before T writes no
# screenshot, and a failure after T does not count; an incomplete stored run is named as such;
# the interactive window stays open until SIGTERM closes it.
set -u
wmr="$1"; src="$2"; sanitized="${3:-0}"
tmp="$(mktemp -d)"; trap 'rm -rf "$tmp"' EXIT
fail=0; n=0
ok() { n=$((n + 1)); if ! eval "$2"; then echo "FAIL $1"; fail=$((fail + 1)); fi; }
line="$src/configs/paper/line.yaml"
# T = 2 s is frame 20 at 10 fps; the overview camera does not depend on earlier frames
small=(--set video.width=320 --set video.height=240 --set video.fps=10 --set time.duration=3 --set video.camera=overview)
if [ "$sanitized" = 1 ]; then
  # Mesa's GLX driver keeps allocations to process exit: the window library's, not ours
  export ASAN_OPTIONS="${ASAN_OPTIONS:+$ASAN_OPTIONS:}detect_leaks=0"
fi

# no display
env -u DISPLAY "$wmr" view "$line" "${small[@]}" 2> "$tmp/err"
rc=$?
ok "no DISPLAY exits 2 (got $rc)" "[ $rc -eq 2 ]"
ok "no DISPLAY says so and points at --video" "grep -q 'no display' '$tmp/err' && grep -q -- '--video' '$tmp/err'"
DISPLAY=:987 "$wmr" view "$line" "${small[@]}" 2> "$tmp/err"
rc=$?
ok "an unreachable display exits 2 (got $rc)" "[ $rc -eq 2 ] && grep -q -- '--video' '$tmp/err'"

# an unreachable display stops the simulation at once: exit 2, and the run was stopped long before
# its end (the message says where: a run that went on to its end would say 1200 s)
DISPLAY=:987 "$wmr" view "$line" --set time.duration=1200 --set limits.max_position_error=1e6 2> "$tmp/err"
rc=$?
reached=$(sed -n 's/.*(the run was stopped at t = \([0-9.e+-]*\) s of 1200 s).*/\1/p' "$tmp/err")
echo "view: unreachable display on a 1200 s run: exit $rc, stopped at t = ${reached:-?} s"
ok "an unreachable display on a long run exits 2 and stops the run before its end (got $rc, t = ${reached:-?} s)" \
  "[ $rc -eq 2 ] && [ -n '$reached' ] && /usr/bin/python3 -c 'import sys; sys.exit(not float(\"$reached\") < 1200)'"

# usage: --force needs --screenshot; --plant analytic is named as the cause
env -u DISPLAY "$wmr" view "$line" --force 2> "$tmp/err"
rc=$?
ok "--force without --screenshot exits 2 naming it (got $rc)" "[ $rc -eq 2 ] && grep -q -- '--force.*--screenshot' '$tmp/err'"
env -u DISPLAY "$wmr" view "$line" --plant analytic 2> "$tmp/err"
rc=$?
ok "--plant analytic exits 2 naming --plant (got $rc)" "[ $rc -eq 2 ] && grep -q -- '--plant analytic chose analytic' '$tmp/err'"

# one X server for the whole test, on a display it picks itself (-displayfd): no xvfb-run, whose
# per-call server, display search and clean-up race with other tests' servers on a loaded machine
command -v Xvfb > /dev/null || { echo "FAIL Xvfb missing (tools/setup.sh --tests installs xvfb)"; exit 1; }
Xvfb -displayfd 3 -screen 0 1280x800x24 -nolisten tcp 3> "$tmp/display" 2> "$tmp/xvfb.log" &
xvfb=$!
trap 'kill "$xvfb" 2> /dev/null; rm -rf "$tmp"' EXIT
for _ in $(seq 600); do  # until the X server is up, or has died
  [ -s "$tmp/display" ] && break
  kill -0 "$xvfb" 2> /dev/null || break
  sleep 0.1
done
[ -s "$tmp/display" ] || { echo "FAIL Xvfb did not start:"; cat "$tmp/xvfb.log"; exit 1; }
display=":$(cat "$tmp/display")"
xview() { DISPLAY="$display" "$wmr" view "$@"; }
xview "$line" "${small[@]}" --screenshot "$tmp/shot.png" --at 2 2> "$tmp/err"
rc=$?
ok "screenshot exits 0 (got $rc: $(head -c 300 "$tmp/err"))" "[ $rc -eq 0 ] && [ -s '$tmp/shot.png' ]"
# the path with and without, at 640x480: at 320x240 the overlay box covers where it runs
xview "$line" "${small[@]}" --set video.width=640 --set video.height=480 --screenshot "$tmp/path.png" --at 2 2> /dev/null
xview "$line" "${small[@]}" --set video.width=640 --set video.height=480 --set video.path=false --screenshot "$tmp/nopath.png" \
  --at 2 2> /dev/null
"$wmr" run "$line" --plant mujoco "${small[@]}" --video "$tmp/v.mp4" --out "$tmp/run" --quiet
frame() { ffmpeg -v error -i "$tmp/v.mp4" -vf "select=eq(n\\,$1)" -vframes 1 "$tmp/frame$1.png"; }
frame 20; frame 0
/usr/bin/python3 - "$tmp" > "$tmp/stats" <<'PY'
import subprocess, sys
import numpy as np
tmp = sys.argv[1]
def load(name, h=240, w=320):
    raw = subprocess.run(["ffmpeg", "-v", "error", "-i", f"{tmp}/{name}", "-f", "rawvideo", "-pix_fmt", "rgb24", "-"],
                         capture_output=True, check=True).stdout
    return np.frombuffer(raw, np.uint8).reshape(h, w, 3).astype(float)
shot, f20, f0 = (load(n) for n in ("shot.png", "frame20.png", "frame0.png"))
path, nopath = (load(n, 480, 640) for n in ("path.png", "nopath.png"))
# the scene, left of the plot and above the time bar and status line
scene = (slice(0, 240 - 40), slice(0, 170))
d20 = np.abs(shot[scene] - f20[scene]).mean()
d0 = np.abs(shot[scene] - f0[scene]).mean()
path_px = int((np.abs(path[:440] - nopath[:440]).max(axis=2) > 40).sum())  # above the status line
grey = shot.mean(axis=2)
box, floor = grey[5:70, 5:110], grey[150:190, 30:150]   # the overlay's box; floor below it
text_px = int((box > 200).sum())
print(f"{d20:.2f} {d0:.2f} {path_px} {text_px} {box.mean():.1f} {floor.mean():.1f}")
PY
read -r d20 d0 path_px text_px box floor < "$tmp/stats"
echo "view: mean |screenshot - video frame at T| $d20, at t = 0 $d0; path pixels $path_px; overlay text pixels $text_px, box $box vs floor $floor"
ok "screenshot close to the video frame at T ($d20 < 8 grey levels)" "/usr/bin/python3 -c 'import sys; sys.exit(not $d20 < 8)'"
ok "and much closer than to the frame at t = 0 ($d20 < $d0 / 2)" "/usr/bin/python3 -c 'import sys; sys.exit(not $d20 < $d0 / 2)'"
ok "reference path drawn ($path_px pixels)" "[ $path_px -gt 100 ]"
ok "overlay drawn: text ($text_px pixels) on a dark box" \
  "[ $text_px -gt 100 ] && /usr/bin/python3 -c 'import sys; sys.exit(not $box < 0.7 * $floor)'"

# a run that ends before T writes no screenshot (exit 1); a screenshot stops the run at T, so a
# failure after T does not count
xview "$line" "${small[@]}" --set limits.max_position_error=0.05 --screenshot "$tmp/never.png" --at 0.5 2> "$tmp/err"
rc=$?
ok "a run ending before --at writes no screenshot (exit 1, got $rc)" \
  "[ $rc -eq 1 ] && [ ! -e '$tmp/never.png' ] && grep -q 'ended before --at 0.5 s.*no screenshot written' '$tmp/err'"
xview "$line" "${small[@]}" --set disturbances.0.start=1 --set disturbances.0.end=2 \
  --set disturbances.0.value=10000 --screenshot "$tmp/early.png" --at 0.5 2> "$tmp/err"
rc=$?
"$wmr" run "$line" --plant mujoco "${small[@]}" --set disturbances.0.start=1 --set disturbances.0.end=2 \
  --set disturbances.0.value=10000 --out "$tmp/late" --quiet 2> /dev/null
late_rc=$?
ok "the same run fails after 0.5 s without the view (exit 1, got $late_rc)" \
  "[ $late_rc -eq 1 ] && grep -q '\"complete\": false' '$tmp/late/metrics.json'"
ok "the screenshot at 0.5 s stops there: exit 0 (got $rc: $(head -c 200 "$tmp/err"))" "[ $rc -eq 0 ] && [ -s '$tmp/early.png' ]"

# existing screenshot
xview "$line" "${small[@]}" --screenshot "$tmp/shot.png" --at 1 2> "$tmp/err"
ok "an existing screenshot is refused without --force (exit 2)" "[ $? -eq 2 ] && grep -q 'force' '$tmp/err'"

# replay
xview "$tmp/run" --screenshot "$tmp/replay.png" --at 1 2> "$tmp/err"
rc=$?
ok "replay of a run directory exits 0 and matches (got $rc)" "[ $rc -eq 0 ] && ! grep -q differs '$tmp/err' && [ -s '$tmp/replay.png' ]"
cp -r "$tmp/run" "$tmp/cut"; rm "$tmp/cut/.wmr-output" 2> /dev/null
/usr/bin/python3 - "$tmp/cut" <<'PY'
import json, sys
d = sys.argv[1]
lines = open(f"{d}/timeseries.csv").read().split("\n")
open(f"{d}/timeseries.csv", "w").write("\n".join(lines[:60]) + "\n")
m = json.load(open(f"{d}/metrics.json"))
m["complete"], m["failure"], m["failure_time"] = False, "interrupted by signal 2", 0.59
json.dump(m, open(f"{d}/metrics.json", "w"))
PY
xview "$tmp/cut" --screenshot "$tmp/cut.png" --at 2 2> "$tmp/err"
rc=$?
ok "an interrupted stored run is reported as incomplete, matching its 60 lines (got $rc: $(head -c 300 "$tmp/err"))" \
  "[ $rc -eq 0 ] && grep -q 'stored run is incomplete.*interrupted by signal 2.*matches its 60 lines' '$tmp/err' && ! grep -q 'end of file' '$tmp/err'"
ok "a replay screenshot says it compared up to T" "xview '$tmp/run' --screenshot '$tmp/r3.png' --at 1 2>&1 | grep -q 'up to t = 1.* where the view stopped'"
/usr/bin/python3 - "$tmp/run/timeseries.csv" <<'PY'
import sys
p = sys.argv[1]
lines = open(p).read().split("\n")
cells = lines[49].split(",")
cells[1] = repr(float(cells[1]) + 1e-6)
lines[49] = ",".join(cells)
open(p, "w").write("\n".join(lines))
PY
xview "$tmp/run" --screenshot "$tmp/replay2.png" --at 1 2> "$tmp/err"
rc=$?
ok "a doctored timeseries.csv is reported (exit 1, got $rc)" "[ $rc -eq 1 ] && grep -q 'differs from .*timeseries.csv at line 50' '$tmp/err'"
xview "$tmp/run" --set time.duration=1 2> "$tmp/err"
ok "a replay takes no overrides (exit 2)" "[ $? -eq 2 ]"

# interactive: the window runs until SIGTERM, then wmr exits 143
DISPLAY="$display" "$wmr" view "$line" --set time.duration=30 2> "$tmp/err" &
viewer=$!
sleep 3
ok "the interactive window is still open after 3 s" "kill -0 $viewer 2> /dev/null"
kill -TERM "$viewer"
wait "$viewer"
rc=$?
ok "and exits 143 (got $rc)" "[ $rc -eq 143 ]"

echo "view: $((n - fail)) passed, $fail failed"
[ "$fail" -eq 0 ]
