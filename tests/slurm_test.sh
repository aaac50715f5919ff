#!/usr/bin/env bash
# docs/sweeps.md's Slurm recipe (tools/slurm/sweep.sbatch) on a real single-node Slurm that this
# test starts in a scratch folder and stops by PID: its own munge key and munged, slurmctld and
# slurmd for this host with its CPUs, on free ports of 127.0.0.1. A 4-task array of a small sweep, the merge
# job after it (afterok) and the plot job after that, every job completed, the logs named, and the
# merged table and JSON lines byte-compared with the unsharded sweep. Needs root (slurmd launches
# the jobs) and Debian's slurm-wlm and munge (tools/setup.sh --tests); ctest label "slurm".
set -u
wmr="$(realpath "$1")"; src="$(cd "$2" && pwd)"
for b in munged mungekey slurmctld slurmd sbatch squeue sinfo scontrol; do
  command -v "$b" > /dev/null || { echo "FAIL $b is not installed (tools/setup.sh --tests installs slurm-wlm and munge)"; exit 1; }
done
[ "$(id -u)" -eq 0 ] || { echo "FAIL slurmd must start as root to launch jobs"; exit 1; }
tmp="$(mktemp -d)"
pids=()
stop() {
  local p
  # jobs of this test's own cluster only (SLURM_CONF), if any are left after a failure
  [ -s "$tmp/slurmctld.pid" ] && [ -n "${SLURM_CONF:-}" ] && scancel --quiet --user="$(id -un)" 2> /dev/null && sleep 1
  for f in "$tmp"/slurmd.pid "$tmp"/slurmctld.pid "$tmp"/munged.pid; do
    [ -s "$f" ] && p="$(cat "$f")" && kill "$p" 2> /dev/null && pids+=("$p")
  done
  for p in "${pids[@]}"; do  # wait for each to exit (they are not our children)
    for _ in $(seq 50); do kill -0 "$p" 2> /dev/null || break; sleep 0.1; done
    kill -9 "$p" 2> /dev/null
  done
  rm -rf "$tmp"
}
trap stop EXIT
die() { echo "FAIL $1"; for l in "$tmp"/*.log; do echo "== $l"; tail -20 "$l"; done; exit 1; }

# munged refuses a socket directory that is not reachable by everyone
chmod 0711 "$tmp"
mkdir -m 0755 "$tmp/munge" "$tmp/spool" "$tmp/state"
mungekey --create --keyfile="$tmp/munge.key" || die "mungekey"
munged --socket="$tmp/munge/socket" --key-file="$tmp/munge.key" --pid-file="$tmp/munged.pid" \
  --log-file="$tmp/munged.log" --seed-file="$tmp/munged.seed" || die "munged did not start"

host="$(hostname -s)"
read -r ctld_port slurmd_port < <(/usr/bin/python3 -c '
import socket
s = [socket.socket() for _ in range(2)]
for x in s: x.bind(("127.0.0.1", 0))
print(*[x.getsockname()[1] for x in s])')
node="$(slurmd -C | head -1)"  # NodeName=HOST CPUs=... RealMemory=...
cpus="$(sed -n 's/.*CPUs=\([0-9]*\).*/\1/p' <<< "$node")"
export SLURM_CONF="$tmp/slurm.conf"
cat > "$SLURM_CONF" <<CONF
ClusterName=wmrtest
SlurmctldHost=$host(127.0.0.1)
SlurmUser=root
SlurmctldPort=$ctld_port
SlurmdPort=$slurmd_port
AuthType=auth/munge
AuthInfo=socket=$tmp/munge/socket
CredType=cred/munge
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
SelectType=select/cons_tres
SelectTypeParameters=CR_Core
StateSaveLocation=$tmp/state
SlurmdSpoolDir=$tmp/spool
SlurmctldPidFile=$tmp/slurmctld.pid
SlurmdPidFile=$tmp/slurmd.pid
SlurmctldLogFile=$tmp/slurmctld.log
SlurmdLogFile=$tmp/slurmd.log
ReturnToService=2
MpiDefault=none
JobCompType=jobcomp/none
AccountingStorageType=accounting_storage/none
$node NodeAddr=127.0.0.1
PartitionName=test Nodes=$host Default=YES MaxTime=INFINITE State=UP
CONF
# Slurm 22.05 autodetects the cgroup version from /sys/fs/cgroup and fails where no cgroup file
# system is mounted there (a chroot, a minimal container). This cluster tracks jobs without
# cgroups (proctrack/linuxproc, task/none): naming a plugin skips the detection.
cgroup_fs="$(stat -f -c %T /sys/fs/cgroup 2> /dev/null || echo none)"
case "$cgroup_fs" in
  cgroup2fs | tmpfs) ;;
  *) echo "CgroupPlugin=cgroup/v1" > "$tmp/cgroup.conf"
     echo "slurm: no cgroup file system on /sys/fs/cgroup ($cgroup_fs): CgroupPlugin=cgroup/v1, unused" ;;
esac
slurmctld -f "$SLURM_CONF" || die "slurmctld did not start"
if ! slurmd -f "$SLURM_CONF"; then
  # a machine where slurmd cannot start even so: skipped (ctest: SKIP_RETURN_CODE 77), saying why
  if grep -q 'cgroup' "$tmp/slurmd.log" 2> /dev/null; then
    echo "skipped: slurmd cannot start here: $(grep -m1 'cgroup' "$tmp/slurmd.log")"
    exit 77
  fi
  die "slurmd did not start"
fi
for _ in $(seq 600); do  # hang guards below are generous: a loaded machine is slow, not broken
  [ "$(sinfo -h -N -o %t 2> /dev/null)" = idle ] && break
  sleep 0.2
done
[ "$(sinfo -h -N -o %t 2> /dev/null)" = idle ] || die "the node did not come up idle"

. "$src/tests/recipe_support.sh"
setup_workspace
cmds="$(recipe "Slurm")"
[ -n "$cmds" ] || die "no '# Slurm:' recipe in docs/sweeps.md"
(cd "$tmp/ws" && sweep=small.yaml n=4 bash -euo pipefail -c "$cmds") > "$tmp/submit.out" 2>&1 ||
  { cat "$tmp/submit.out"; die "the recipe failed"; }
last_job="$(sed -n 's/^Submitted batch job \([0-9]*\)$/\1/p' "$tmp/submit.out" | tail -1)"
[ -n "$last_job" ] || { cat "$tmp/submit.out"; die "no job id in the recipe's output"; }
for _ in $(seq 3000); do
  [ -z "$(squeue -h -o %i 2> /dev/null)" ] && break
  sleep 0.2
done
[ -z "$(squeue -h -o %i)" ] || { squeue; die "jobs still queued after 600 s"; }
# every job of the recipe completed: 4 array tasks, the merge and the plots
states="$(scontrol -o show job | sed -n 's/.*JobState=\([A-Z_]*\).*/\1/p' | sort | uniq -c | xargs)"
fail=0
[ "$states" = "6 COMPLETED" ] || { echo "FAIL jobs ended: $states (want 6 COMPLETED)"; cat "$tmp"/ws/slurm-*.out; fail=1; }
# the merge's and the plots' logs are named without an array index
ls "$tmp"/ws/slurm-wmr-sweep-merge-*.out "$tmp"/ws/slurm-wmr-sweep-report-*.out > /dev/null 2>&1 ||
  { echo "FAIL no slurm-wmr-sweep-merge-JOB.out and -report-JOB.out:"; ls "$tmp/ws"; fail=1; }
ls "$tmp"/ws/slurm-*_4294967294.out > /dev/null 2>&1 && { echo "FAIL a log named with %a outside an array"; fail=1; }
[ -s "$tmp/ws/sweep/merged/boxplots.png" ] || { echo "FAIL the report job drew no sweep/merged/boxplots.png"; fail=1; }
# the array's tasks ran (one job record each) and every shard is there
[ "$(ls -d "$tmp/ws"/sweep/shard-* 2> /dev/null | wc -l)" -eq 4 ] || { echo "FAIL not 4 shard directories"; fail=1; }
[ -d "$tmp/ws/sweep/merged" ] && { same_as_unsharded "$tmp/ws/sweep/merged" || fail=1; }
[ -d "$tmp/ws/sweep/merged" ] || { echo "FAIL no sweep/merged"; fail=1; }
# the tuning recipe: two array tasks and the finishing job, the gains byte-equal to one machine's
tune_cmds="$(awk -v head="    # Slurm tuning:" 'index($0, head) == 1 { on = 1; next } on && /^$/ { exit }
  on { sub(/^    /, ""); if ($0 !~ /^#/ && $0 !~ /^args=/) print }' "$src/docs/sweeps.md")"
[ -n "$tune_cmds" ] || die "no '# Slurm tuning:' recipe in docs/sweeps.md"
tiny="--controllers kanayama,pid --seeds 1 --scale 0.03"
(cd "$tmp/ws" && args="$tiny --out gains.yaml" n=2 bash -euo pipefail -c "$tune_cmds") > "$tmp/tune-submit.out" 2>&1 ||
  { cat "$tmp/tune-submit.out"; die "the tuning recipe failed"; }
for _ in $(seq 3000); do
  [ -z "$(squeue -h -o %i 2> /dev/null)" ] && break
  sleep 0.2
done
[ -z "$(squeue -h -o %i)" ] || { squeue; die "tuning jobs still queued after 600 s"; }
states="$(scontrol -o show job | grep 'JobName=wmr-tune ' | sed -n 's/.*JobState=\([A-Z_]*\).*/\1/p' | sort | uniq -c | xargs)"
[ "$states" = "3 COMPLETED" ] || { echo "FAIL tuning jobs ended: $states (want 3 COMPLETED)"; cat "$tmp"/ws/slurm-wmr-tune-*.out; fail=1; }
[ -s "$tmp/ws/tune.jsonl.task-0" ] && [ -s "$tmp/ws/tune.jsonl.task-1" ] ||
  { echo "FAIL the array tasks wrote no journals of their own:"; ls "$tmp/ws"; fail=1; }
ls "$tmp"/ws/slurm-wmr-tune-finish-*.out > /dev/null 2>&1 || { echo "FAIL no slurm-wmr-tune-finish-JOB.out"; fail=1; }
# shellcheck disable=SC2086  # $tiny is the recipe's word list
(cd "$tmp/ws" && /usr/bin/python3 tools/tune.py --wmr build/wmr $tiny --out local.yaml > "$tmp/tune-local.out" 2>&1) ||
  { cat "$tmp/tune-local.out"; fail=1; }
cmp -s "$tmp/ws/gains.yaml" "$tmp/ws/local.yaml" ||
  { echo "FAIL the array's gains differ from one machine's:"; diff "$tmp/ws/gains.yaml" "$tmp/ws/local.yaml"; fail=1; }
echo "slurm: $([ $fail -eq 0 ] && echo passed || echo failed) ($cpus CPUs on $host)"
exit $fail
