#!/usr/bin/env bash
# docs/sweeps.md's GNU parallel recipe, run as written with this machine (":") as the host list
# and 4 shards, gives the unsharded sweep's table and JSON lines byte for byte, in the shard
# layout of the Slurm recipe (sweep/shard-K, sweep/merged), and its optional plot step draws.
set -u
wmr="$(realpath "$1")"; src="$(cd "$2" && pwd)"
command -v parallel > /dev/null || { echo "FAIL GNU parallel is not installed (tools/setup.sh --tests installs it)"; exit 1; }
tmp="$(mktemp -d)"; trap 'rm -rf "$tmp"' EXIT
. "$src/tests/recipe_support.sh"
setup_workspace
cmds="$(recipe "GNU parallel")"
[ -n "$cmds" ] || { echo "FAIL no '# GNU parallel:' recipe in docs/sweeps.md"; exit 1; }
echo ":" > "$tmp/ws/hosts"
# parallel reads ~/.parallel; keep it in the scratch folder
(cd "$tmp/ws" && HOME="$tmp" sweep=small.yaml n=4 bash -euo pipefail -c "$cmds") > "$tmp/log" 2>&1
rc=$?
[ $rc -eq 0 ] || { echo "FAIL the recipe exited $rc:"; echo "$cmds"; cat "$tmp/log"; exit 1; }
fail=0
[ "$(ls -d "$tmp/ws"/sweep/shard-* | wc -l)" -eq 4 ] || { echo "FAIL not 4 shard directories sweep/shard-K"; fail=1; }
same_as_unsharded "$tmp/ws/sweep/merged" || fail=1
[ -s "$tmp/ws/sweep/merged/boxplots.png" ] || { echo "FAIL the optional plot step drew no sweep/merged/boxplots.png"; fail=1; }
echo "parallel: $([ $fail -eq 0 ] && echo passed || echo failed)"
exit $fail
