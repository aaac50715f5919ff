#!/usr/bin/env bash
# The renderer is out of the default process: wmr links no OSMesa/LLVM, `wmr --help` and a run
# without video load neither (the dynamic loader's own record, LD_DEBUG=files, lists every
# object a process maps, dlopen()ed ones included), a video run loads them from the library
# beside the binary, and a binary without that library says so (exit 1, no video). Peak RSS of
# no-video runs of the paper scenarios on both plants is at most 25 MB (not under sanitizers,
# whose shadow memory is the measure there).
set -u
wmr="$1"; src="$2"; sanitized="${3:-0}"
tmp="$(mktemp -d)"; trap 'rm -rf "$tmp"' EXIT
fail=0; n=0
ok() { n=$((n + 1)); if ! eval "$2"; then echo "FAIL $1"; fail=$((fail + 1)); fi; }
line="$src/configs/paper/line.yaml"
small=(--set video.width=64 --set video.height=48 --set video.fps=5 --set time.duration=0.4)
gl='libLLVM|libOSMesa|libz3|libicu'

ok "wmr links no GL driver" "! ldd '$wmr' | grep -Eqi '$gl'"
ok "the OSMesa renderer library does" "ldd '$(dirname "$wmr")/libwmr_render_osmesa.so' | grep -qi libOSMesa"
loaded() { LD_DEBUG=files "$@" 2>&1 >/dev/null | grep -Eo "file=[^ ]*($gl)[^ ]*" | sort -u; }
ok "--help loads no GL driver" "[ -z \"\$(loaded '$wmr' --help)\" ]"
ok "a no-video mujoco run loads none" \
  "[ -z \"\$(loaded '$wmr' run '$line' --plant mujoco --out '$tmp/a' --quiet ${small[*]})\" ]"
ok "a video run loads OSMesa" \
  "loaded '$wmr' run '$line' --plant mujoco --out '$tmp/b' --video '$tmp/b.mp4' --quiet ${small[*]} | grep -q libOSMesa"
ok "the video was written" "[ -s '$tmp/b.mp4' ]"

# a wmr without the library beside it
mkdir "$tmp/bin" && cp "$wmr" "$tmp/bin/wmr"
"$tmp/bin/wmr" run "$line" --plant mujoco --out "$tmp/c" --video "$tmp/c.mp4" "${small[@]}" 2> "$tmp/err"
rc=$?
ok "a missing renderer exits 1 (got $rc)" "[ $rc -eq 1 ]"
ok "a missing renderer is named, with where it was looked for" \
  "grep -q 'cannot load the renderer libwmr_render_osmesa.so' '$tmp/err' && grep -q '$tmp/bin/libwmr_render_osmesa.so: not found' '$tmp/err'"
ok "a missing renderer leaves no video" "[ ! -e '$tmp/c.mp4' ]"
ok "a missing renderer does not stop runs without video" \
  "'$tmp/bin/wmr' run '$line' --plant mujoco --out '$tmp/d' --quiet ${small[*]}"

if [ "$sanitized" = 1 ]; then
  echo "skipped: peak RSS bound (sanitizer build)"
else
  for cfg in "$src"/configs/paper/*.yaml; do
    for plant in analytic mujoco; do
      /usr/bin/time -f '%M' -o "$tmp/rss" "$wmr" run "$cfg" --plant "$plant" --out "$tmp/r" --force --quiet
      rss=$(cat "$tmp/rss")
      echo "peak RSS $(basename "$cfg") $plant: $rss kB"
      ok "peak RSS of $(basename "$cfg") on $plant $rss kB <= 25 MB" "[ $rss -le 25600 ]"
    done
  done
fi

echo "render_split: $((n - fail)) passed, $fail failed"
[ "$fail" -eq 0 ]
