#!/usr/bin/env bash
# Headless video: a short render is H.264/yuv420p with the expected frame count and duration,
# its frames are not blank, the robot moves, the ghost changes the picture, the reference-point
# marker is drawn, the overlay box is opaque, the run's numbers do not depend on rendering, a missing, failing or empty-handed ffmpeg is an error (exit 1, no
# file), and one SIGINT ends a run whose ffmpeg hangs (exit 130, ffmpeg killed, no file).
set -u
wmr="$1"; src="$2"
tmp="$(mktemp -d)"; trap 'rm -rf "$tmp"' EXIT
fail=0; n=0
ok() { n=$((n + 1)); if ! eval "$2"; then echo "FAIL $1"; fail=$((fail + 1)); fi; }
line="$src/configs/paper/line.yaml"
small=(--set video.width=160 --set video.height=120 --set video.fps=10 --set time.duration=2)

"$wmr" run "$line" --plant mujoco --controller ahftsmc --video "$tmp/a.mp4" --out "$tmp/a" --quiet "${small[@]}"
ok "render exits 0" "[ $? -eq 0 ]"
probe() { ffprobe -v error -select_streams v:0 -count_frames -show_entries "stream=$2" -of default=nw=1:nk=1 "$1"; }
ok "h264" "[ \"$(probe "$tmp/a.mp4" codec_name)\" = h264 ]"
ok "yuv420p" "[ \"$(probe "$tmp/a.mp4" pix_fmt)\" = yuv420p ]"
# frames at t = k/10 for k = 0..20: 21 frames, 2.1 s
ok "21 frames" "[ \"$(probe "$tmp/a.mp4" nb_read_frames)\" = 21 ]"
dur="$(ffprobe -v error -show_entries format=duration -of default=nw=1:nk=1 "$tmp/a.mp4")"
ok "duration 2.1 s (got $dur)" "/usr/bin/python3 -c 'import sys; sys.exit(abs(float(\"$dur\") - 2.1) > 0.02)'"
ok "no partial file left" "[ -z \"\$(ls $tmp | grep partial)\" ]"

# pixel statistics of decoded frames (gray, 160x120)
frames() { ffmpeg -v error -i "$1" -f rawvideo -pix_fmt gray -; }
frames "$tmp/a.mp4" > "$tmp/a.gray"
/usr/bin/python3 - "$tmp/a.gray" <<'PY' > "$tmp/stats"
import sys
data = open(sys.argv[1], "rb").read()
size = 160 * 120
frames = [data[i:i + size] for i in range(0, len(data), size)]
def var(f):
    m = sum(f) / len(f)
    return sum((p - m) ** 2 for p in f) / len(f)
diff = sum(abs(a - b) for a, b in zip(frames[0], frames[-1])) / size
print(len(frames), min(var(frames[0]), var(frames[-1])), diff)
PY
read -r nframes variance diff < "$tmp/stats"
ok "decoded 21 frames ($nframes)" "[ $nframes -eq 21 ]"
# a uniform frame has variance 0; the floor checker alone gives hundreds
ok "frames not blank (variance $variance)" "/usr/bin/python3 -c 'import sys; sys.exit(not $variance > 50)'"
# the follow camera tracks the robot, so the floor moves under it: mean |difference| > 2 grey levels
ok "robot moves between first and last frame (mean diff $diff)" "/usr/bin/python3 -c 'import sys; sys.exit(not $diff > 2)'"

# ghost on / off: same run, different picture
"$wmr" run "$line" --plant mujoco --controller ahftsmc --video "$tmp/b.mp4" --out "$tmp/b" --quiet "${small[@]}" --set video.ghost=false
frames "$tmp/b.mp4" > "$tmp/b.gray"
ok "ghost changes the picture" "! cmp -s $tmp/a.gray $tmp/b.gray"
ok "rendering does not change the run" "cmp -s $tmp/a/timeseries.csv $tmp/b/timeseries.csv"
"$wmr" run "$line" --plant mujoco --controller ahftsmc --out "$tmp/c" --quiet "${small[@]}"
ok "same run without video" "cmp -s $tmp/a/timeseries.csv $tmp/c/timeseries.csv"

# the reference-point marker and the overlay, at 640x480 (the overlay's size): the marker adds
# dark pixels; the overlay box is opaque, so that nothing of the moving scene (path, trails,
# floor) shows through it: its background is the same dark grey in the first and the last frame
big=(--set video.fps=10 --set time.duration=2 --set initial.x=0.15)  # the robot off the reference
"$wmr" run "$line" --plant mujoco --controller hsmc --video "$tmp/m1.mp4" --out "$tmp/m1" --quiet "${big[@]}"
"$wmr" run "$line" --plant mujoco --controller hsmc --video "$tmp/m0.mp4" --out "$tmp/m0" --quiet "${big[@]}" \
  --set video.marker=false
ok "the marker does not change the run" "cmp -s $tmp/m1/timeseries.csv $tmp/m0/timeseries.csv"
frames "$tmp/m1.mp4" > "$tmp/m1.gray"
frames "$tmp/m0.mp4" > "$tmp/m0.gray"
/usr/bin/python3 - "$tmp/m1.gray" "$tmp/m0.gray" <<'PY' > "$tmp/stats"
import sys
import numpy as np
on, off = (np.frombuffer(open(p, "rb").read(), np.uint8).reshape(-1, 480, 640).astype(float) for p in sys.argv[1:3])
darker = int(((off[10] - on[10]) > 60).sum())  # frame 10, t = 1 s: pixels the marker darkens
box = (slice(12, 130), slice(12, 240))         # inside the overlay's box
bg = (on[0][box] < 90) & (on[-1][box] < 90)    # not text
change = float(np.abs(on[0][box] - on[-1][box])[bg].mean())
level = float(np.median(on[-1][box][bg]))
floor_change = float(np.abs(on[0][300:, :] - on[-1][300:, :]).mean())  # the scene below does move
print(darker, f"{change:.2f}", f"{level:.1f}", f"{floor_change:.2f}")
PY
read -r darker change level floor_change < "$tmp/stats"
echo "video: marker darkens $darker px; overlay background changes $change grey levels (level $level) while the floor changes $floor_change"
ok "the reference-point marker is drawn ($darker pixels darker with it)" "[ $darker -gt 150 ]"
ok "the overlay box is opaque: its background does not change with the scene ($change < 3, floor $floor_change)" \
  "/usr/bin/python3 -c 'import sys; sys.exit(not ($change < 3 and $floor_change > 5 and $level < 40))'"

# an ffmpeg that is missing, fails, or exits 0 without writing anything: exit 1, the reason on
# stderr, no video and no temporary
failing_ffmpeg() {  # WHAT FFMPEG NAME STDERR-PATTERN
  WMR_FFMPEG="$2" "$wmr" run "$line" --plant mujoco --video "$tmp/$3.mp4" --out "$tmp/$3" "${small[@]}" 2> "$tmp/err"
  local rc=$?
  ok "$1 ffmpeg exits 1 (got $rc)" "[ $rc -eq 1 ]"
  ok "$1 ffmpeg is reported" "grep -q '$4' $tmp/err"
  ok "$1 ffmpeg leaves no video" "[ ! -e $tmp/$3.mp4 ] && [ -z \"\$(ls -a $tmp | grep mp4.partial)\" ]"
}
failing_ffmpeg missing /nonexistent/ffmpeg d 'cannot start.*ffmpeg'
printf '#!/bin/sh\nexit 3\n' > "$tmp/badffmpeg"; chmod +x "$tmp/badffmpeg"
failing_ffmpeg failing "$tmp/badffmpeg" e 'ffmpeg'
printf '#!/bin/sh\ncat > /dev/null\n' > "$tmp/eatffmpeg"; chmod +x "$tmp/eatffmpeg"
failing_ffmpeg empty-output "$tmp/eatffmpeg" g 'wrote nothing'
# an ffmpeg that never reads: one SIGINT ends the run without waiting for ffmpeg (which would
# mark hang.done after its 40 s), kills ffmpeg and leaves no video
printf '#!/bin/sh\necho $$ > "${0%%/*}/hang.pid"\nsleep 40\necho done > "${0%%/*}/hang.done"\n' > "$tmp/hangffmpeg"; chmod +x "$tmp/hangffmpeg"
WMR_FFMPEG="$tmp/hangffmpeg" "$wmr" run "$line" --plant mujoco --video "$tmp/h.mp4" --out "$tmp/h" \
  "${small[@]}" --set time.duration=5 2> "$tmp/err" &
wpid=$!
for _ in $(seq 100); do [ -s "$tmp/hang.pid" ] && break; sleep 0.1; done
sleep 1  # the run is now blocked on the full pipe
kill -INT "$wpid"
wait "$wpid"
rc=$?
ok "one SIGINT ends a run on a hung ffmpeg without waiting for it" "[ ! -e $tmp/hang.done ]"
ok "interrupted run exits 130 (got $rc)" "[ $rc -eq 130 ]"
ok "interrupted run says so" "grep -q 'interrupted' $tmp/err && grep -q 'no video written' $tmp/err"
hpid="$(cat "$tmp/hang.pid" 2> /dev/null)"
ok "hung ffmpeg is killed (pid $hpid)" "[ -n \"$hpid\" ] && ! kill -0 $hpid 2> /dev/null"
[ -n "$hpid" ] && kill -KILL "$hpid" 2> /dev/null
ok "interrupted run leaves no video" "[ ! -e $tmp/h.mp4 ] && [ -z \"\$(ls -a $tmp | grep mp4.partial)\" ]"
# --video on the analytic plant is a usage error
"$wmr" run "$line" --plant analytic --video "$tmp/f.mp4" --out "$tmp/f" "${small[@]}" 2> "$tmp/err"
ok "video needs mujoco (exit 2)" "[ $? -eq 2 ] && grep -q 'needs the mujoco plant' $tmp/err"

# compare renders chosen runs, two at a time
"$wmr" compare "$line" "$src/configs/paper/sine.yaml" --controllers ahftsmc,hsmc --plants analytic,mujoco \
  --video-for ahftsmc --jobs 2 --out "$tmp/cmp" "${small[@]}" > /dev/null
ok "compare --video-for exits 0" "[ $? -eq 0 ]"
for sc in paper-line paper-sine; do
  ok "compare video for $sc" "[ \"\$(probe $tmp/cmp/$sc/mujoco/ahftsmc/video.mp4 nb_read_frames)\" = 21 ]"
  ok "no video for hsmc ($sc)" "[ ! -e $tmp/cmp/$sc/mujoco/hsmc/video.mp4 ]"
done
ok "compare leaves no temporary videos" "[ ! -e $tmp/cmp/.videos ]"

echo "video: $((n - fail)) passed, $fail failed"
[ "$fail" -eq 0 ]
