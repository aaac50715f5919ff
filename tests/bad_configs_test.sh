#!/usr/bin/env bash
# Every file in tests/bad_configs/ must give exit 2 from `wmr validate` and `wmr run`, one
# message naming the file (and line and key) as its "# expect:" comment says, and no output.
# With a third and fourth argument, every file in OVERLAYS_DIR is a bad --overlay over the good
# scenario GOOD: run, validate, compare and sweep each name the overlay, its line and key.
set -u
wmr="$1"; dir="$2"; overlays="${3:-}"; good="${4:-}"
tmp="$(mktemp -d)"; trap 'rm -rf "$tmp"' EXIT
fail=0; n=0
for f in "$dir"/*.yaml; do
  expect="$(sed -n 's/^# expect: //p' "$f" | head -1)"
  base="$(basename "$f")"
  for cmd in validate run; do
    n=$((n + 1))
    if [ "$cmd" = run ]; then
      "$wmr" run "$f" --out "$tmp/out-$base" > "$tmp/o" 2> "$tmp/e"; rc=$?
    else
      "$wmr" validate "$f" > "$tmp/o" 2> "$tmp/e"; rc=$?
    fi
    if [ $rc -ne 2 ]; then echo "FAIL $base ($cmd): exit $rc, want 2"; cat "$tmp/e"; fail=$((fail + 1)); continue; fi
    if ! grep -qF -- "$f" "$tmp/e" || ! grep -qF -- "$expect" "$tmp/e"; then
      echo "FAIL $base ($cmd): stderr lacks '$f' and '$expect':"; cat "$tmp/e"; fail=$((fail + 1)); continue
    fi
    if [ "$cmd" = run ] && [ -e "$tmp/out-$base" ]; then echo "FAIL $base: output directory created"; fail=$((fail + 1)); fi
  done
done
# Files that are not regular files, or too large, fail before they are read (no hang on a FIFO
# or /dev/zero); they cannot live in the corpus, so they are made here.
special="$(mktemp -d)"; trap 'rm -rf "$tmp" "$special"' EXIT
mkdir "$special/dir.yaml"; mkfifo "$special/fifo.yaml"; truncate -s 11M "$special/big.yaml"
for f in "$special/dir.yaml" /dev/zero "$special/fifo.yaml" "$special/big.yaml"; do
  case "$f" in *big.yaml) expect="the file is larger than 10 MB" ;; *) expect="not a regular file" ;; esac
  for cmd in validate run; do
    n=$((n + 1))
    if [ "$cmd" = run ]; then
      timeout 20 "$wmr" run "$f" --out "$tmp/out-special" > "$tmp/o" 2> "$tmp/e"; rc=$?
    else
      timeout 20 "$wmr" validate "$f" > "$tmp/o" 2> "$tmp/e"; rc=$?
    fi
    if [ $rc -ne 2 ] || ! grep -qF -- "$f: $expect" "$tmp/e"; then
      echo "FAIL $f ($cmd): exit $rc, want 2 and '$f: $expect':"; cat "$tmp/e"; fail=$((fail + 1))
    fi
  done
done

# A model whose <include> or asset (a mesh) is a FIFO fails at once, naming that file: wmr reads
# every file of the model itself before MuJoCo compiles it.
src="$(cd "$dir/../.." && pwd)"
mkdir "$special/inc" "$special/mesh"
cp "$src/models/scene.xml" "$special/inc/scene.xml" && mkfifo "$special/inc/wmr3.xml"
cp "$src/models/scene.xml" "$src/models/wmr3.xml" "$special/mesh/" && mkfifo "$special/mesh/part.stl"
sed -i 's|</asset>|<mesh name="part" file="part.stl"/></asset>|' "$special/mesh/scene.xml"
for model in inc mesh; do
  printf 'plant:\n  type: mujoco\n  model: %s\n' "$special/$model/scene.xml" > "$special/$model.yaml"
  case $model in inc) expect="<include> $special/inc/wmr3.xml: not a regular file (a FIFO)" ;;
                 mesh) expect="the asset $special/mesh/part.stl: not a regular file (a FIFO)" ;; esac
  for cmd in validate run; do
    n=$((n + 1))
    if [ "$cmd" = run ]; then
      timeout 20 "$wmr" run "$special/$model.yaml" --out "$tmp/out-special" > "$tmp/o" 2> "$tmp/e"; rc=$?
    else
      timeout 20 "$wmr" validate "$special/$model.yaml" > "$tmp/o" 2> "$tmp/e"; rc=$?
    fi
    if [ $rc -ne 2 ] || ! grep -qF -- "$expect" "$tmp/e"; then
      echo "FAIL $model.yaml ($cmd): exit $rc, want 2 and '$expect':"; cat "$tmp/e"; fail=$((fail + 1))
    fi
  done
done

if [ -n "$overlays" ]; then
  printf 'name: bad-overlay-sweep\nbase: %s\ndraws: 1\nvary: []\n' "$good" > "$tmp/sweep.yaml"
  for f in "$overlays"/*.yaml; do
    expect="$(sed -n 's/^# expect: //p' "$f" | head -1)"
    for cmd in validate run compare sweep; do
      n=$((n + 1))
      case $cmd in
        validate) "$wmr" validate "$good" --overlay "$f" > "$tmp/o" 2> "$tmp/e"; rc=$? ;;
        run) "$wmr" run "$good" --overlay "$f" --out "$tmp/out-ov" > "$tmp/o" 2> "$tmp/e"; rc=$? ;;
        compare) "$wmr" compare "$good" --overlay "$f" --plants analytic --out "$tmp/out-ov" > "$tmp/o" 2> "$tmp/e"; rc=$? ;;
        sweep) "$wmr" sweep "$tmp/sweep.yaml" --overlay "$f" --plants analytic --out "$tmp/out-ov" > "$tmp/o" 2> "$tmp/e"; rc=$? ;;
      esac
      if [ $rc -ne 2 ] || ! grep -qF -- "$f$expect" "$tmp/e"; then
        echo "FAIL overlay $(basename "$f") ($cmd): exit $rc, want 2 and '$f$expect':"; cat "$tmp/e"; fail=$((fail + 1))
      fi
      if [ -e "$tmp/out-ov" ]; then echo "FAIL overlay $(basename "$f") ($cmd): output written"; rm -rf "$tmp/out-ov"; fail=$((fail + 1)); fi
    done
  done
  rm -f "$tmp/sweep.yaml"
fi

n=$((n + 1))
if [ -n "$(ls -A "$tmp" | grep -v '^[oe]$')" ]; then echo "FAIL: something was written: $(ls -A "$tmp")"; fail=$((fail + 1)); fi
echo "bad_configs: $((n - fail)) passed, $fail failed"
[ "$fail" -eq 0 ]
