#!/usr/bin/env bash
# Progress on stderr, verb by verb (docs/cli.md): sweep, compare and a run's video print
# done/total, rate and ETA; on a terminal (a pty from `script`) as one line redrawn with
# carriage returns, otherwise as plain lines at the start and the end; nothing with -q; -v adds
# a line per finished run. Asserts what is printed, never how fast.
set -u
wmr="$(realpath "$1")"; src="$(cd "$2" && pwd)"
tmp="$(mktemp -d)"; trap 'rm -rf "$tmp"' EXIT
cd "$tmp"
fail=0; n=0
ok() { n=$((n + 1)); if ! eval "$2"; then echo "FAIL $1"; fail=$((fail + 1)); cat err 2>/dev/null | head -5; fi; }
on_tty() { script -qec "$1" tty.log > /dev/null; }  # the command with stdout and stderr on a pty: tty.log
# a machine where no pseudo-terminal can be made (no devpts) skips the terminal checks, saying why
skipped=0
pty_why="$(script -qec true /dev/null 2>&1 > /dev/null)" && pty_why=""
if [ -n "$pty_why" ] || ! script -qec true /dev/null > /dev/null 2>&1; then
  pty_why="${pty_why:-script cannot run a command on a pseudo-terminal}"
  on_tty() { :; }
fi
tty_ok() {  # a check of what a terminal shows
  if [ -n "$pty_why" ]; then skipped=$((skipped + 1)); echo "SKIP $1: no pseudo-terminal ($pty_why)"; else ok "$@"; fi
}
has_cr() { grep -q $'\r' "$1"; }
line="$src/configs/paper/line.yaml"
printf 'name: p\nbase: %s\ndraws: 3\nseed: 1\nplants: [analytic]\ncontrollers: [hsmc]\nsets: [time.duration=1]\nvary:\n  - {key: initial.x, uniform: [0, 0.1], mode: offset}\n' "$line" > p.yaml

# not a terminal: plain lines, first and last
"$wmr" sweep p.yaml -o s1 > out 2> err
ok "sweep, log: a line at the start" "grep -qx 'sweep: 0/3 runs (0 %)' err"
ok "sweep, log: a line at the end with the rate" "grep -Eq '^sweep: 3/3 runs in .*runs/s|s/run' err"
ok "sweep, log: no carriage return" "! has_cr err"
"$wmr" sweep p.yaml -o s2 -q > out 2> err
ok "sweep -q: nothing on stderr or stdout" "[ ! -s err ] && [ ! -s out ]"
"$wmr" sweep p.yaml -o s3 -v > out 2> err
ok "sweep -v: a line per run" "[ \$(grep -c '^sweep: draw [0-9] hsmc analytic: position rmse' err) = 3 ]"

# a terminal: one live line, redrawn in place
on_tty "'$wmr' sweep p.yaml -o s4"
tty_ok "sweep, terminal: the line is redrawn with carriage returns" "has_cr tty.log && grep -q \$'\\rsweep: 0/3 runs' tty.log"
tty_ok "sweep, terminal: the last state stays" "grep -q 'sweep: 3/3 runs in ' tty.log"
on_tty "'$wmr' sweep p.yaml -o s5 -q"
tty_ok "sweep -q, terminal: no progress" "! grep -q 'runs (' tty.log && ! grep -q 'runs in ' tty.log"

"$wmr" compare "$line" --controllers hsmc,kanayama --plants analytic --set time.duration=1 -o c1 > out 2> err
ok "compare, log: start and end lines" "grep -qx 'compare: 0/2 runs (0 %)' err && grep -q '^compare: 2/2 runs in ' err"
on_tty "'$wmr' compare '$line' --controllers hsmc,kanayama --plants analytic --set time.duration=1 -o c2"
tty_ok "compare, terminal: a live line" "has_cr tty.log && grep -q 'compare: 2/2 runs in ' tty.log"
"$wmr" compare "$line" --controllers hsmc,kanayama --plants analytic --set time.duration=1 -o c3 -q > out 2> err
ok "compare -q: silent" "[ ! -s err ] && [ ! -s out ]"
"$wmr" compare "$line" --controllers hsmc,kanayama --plants analytic --set time.duration=1 -o c4 -v > out 2> err
ok "compare -v: a line per run" "grep -q '^compare: paper-line/analytic/kanayama: rmse x' err"

"$wmr" run "$line" --plant mujoco --set time.duration=1 --video v1.mp4 -o r1 > out 2> err
ok "run --video, log: frames done" "grep -q '^video: 0/[0-9]* frames (0 %)' err && grep -q '^video: \\([0-9]*\\)/\\1 frames in ' err"
on_tty "'$wmr' run '$line' --plant mujoco --set time.duration=1 --video v2.mp4 -o r2"
tty_ok "run --video, terminal: a live line" "has_cr tty.log && grep -q 'video: [0-9]*/[0-9]* frames in ' tty.log"
"$wmr" run "$line" --plant mujoco --set time.duration=1 --video v3.mp4 -o r3 -q > out 2> err
ok "run --video -q: silent, the video written" "[ ! -s err ] && [ ! -s out ] && [ -s v3.mp4 ]"

echo "progress_lines: $((n - fail)) passed, $fail failed, $skipped skipped"
[ "$fail" -eq 0 ] || exit 1
[ "$skipped" -eq 0 ] || exit 77  # ctest: skipped (SKIP_RETURN_CODE), the reason printed above
