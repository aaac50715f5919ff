#!/usr/bin/env bash
# The main job: set up (packages, build), then run the benchmark (the held-out test suite, the
# paper's comparison on both plants, the sweeps) and regenerate the committed report
# (results/README.md, the leaderboard page results/index.html, results/ahftsmc.md, results/figures/) and the
# README's verdict line.
# Usage: tools/run.sh
set -euo pipefail
here="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
cd "$here"
tools/setup.sh
# a sweep resumes into its directory; the main job starts it afresh
rm -rf results/runs/generated-realistic results/runs/generated-ideal results/runs/sweep-paper-robustness results/runs/sweep-paper-robustness-realistic results/runs/sweep-noise-delay results/runs/sweep-noise-delay-extended \
  results/runs/sweep-noise-delay-observer results/runs/test-suite-seed* results/runs/test-suite-cell-*
wmr="${BUILD_DIR:-build}/wmr"
runs=results/runs/paper

# the second protocol's verdict (docs/benchmark.md): the generated suite under the realistic conditions with
# the gains tuned under them, and the same suite in the ideal world with the first protocol's gains; run
# once the realistic tuning has every controller (configs/TUNING.md), until then the report says what waits
verdict_args=()
rc=0
pending="$(/usr/bin/python3 tools/tune.py --wmr "$wmr" --realistic-pending)" || rc=$?
[ "$rc" -eq 0 ] || [ "$rc" -eq 3 ] || exit "$rc"  # 3: controllers pending; anything else an error
if [ "$rc" -eq 0 ]; then
  "$wmr" compare configs/suites/generated/*.yaml --overlay configs/tuning/realistic/benchmark.yaml \
    --overlay configs/conditions/realistic.yaml --plants analytic,mujoco --out results/runs/generated-realistic \
    --force > /dev/null || [ $? -eq 1 ]  # a failed run is a result
  "$wmr" compare configs/suites/generated/*.yaml --overlay configs/tuning/benchmark.yaml \
    --overlay configs/conditions/ideal.yaml --plants analytic,mujoco --out results/runs/generated-ideal \
    --force > /dev/null || [ $? -eq 1 ]
  # the robustness sweep with the verdict's gains under the verdict's conditions
  "$wmr" sweep configs/sweeps/paper-robustness.yaml --overlay configs/tuning/realistic/benchmark.yaml \
    --overlay configs/conditions/realistic.yaml --out results/runs/sweep-paper-robustness-realistic > /dev/null || [ $? -eq 1 ]
  verdict_args=(--verdict results/runs/generated-realistic --verdict-ideal results/runs/generated-ideal
                --sweep-realistic results/runs/sweep-paper-robustness-realistic)
else
  verdict_args=(--verdict-pending "$pending")
fi
# the first protocol's verdict: the held-out test suite, every controller with its benchmark gains (docs/benchmark.md),
# then the same suite with each tuning seed's own gains (is the verdict the same for every seed?)
"$wmr" compare configs/suites/test/*.yaml --overlay configs/tuning/benchmark.yaml --plants analytic,mujoco \
  --out results/runs/test-suite --force > /dev/null || [ $? -eq 1 ]  # a failed run is a result
seed_suites=()
for f in configs/tuning/seeds/benchmark-seed*.yaml; do
  [ -e "$f" ] || continue  # no seeds tuned: the report says so
  n="${f##*benchmark-seed}"; n="${n%.yaml}"
  "$wmr" compare configs/suites/test/*.yaml --overlay "$f" --plants analytic,mujoco \
    --out "results/runs/test-suite-seed$n" --force > /dev/null || [ $? -eq 1 ]
  seed_suites+=("results/runs/test-suite-seed$n")
done
# the factorial (structure x FTDO, each cell with its own gains) on the held-out suite
cell_suites=()
for f in configs/tuning/cells/*.yaml; do
  c="$(basename "$f" .yaml)"
  "$wmr" compare configs/suites/test/*.yaml --overlay "$f" --plants analytic,mujoco \
    --out "results/runs/test-suite-cell-$c" --force > /dev/null || [ $? -eq 1 ]
  cell_suites+=("results/runs/test-suite-cell-$c")
done

"$wmr" compare configs/paper/line.yaml configs/paper/sine.yaml --plants analytic,mujoco --video-for ahftsmc \
  --out "$runs" --force
# the factorial: controller x FTDO x structure, each cell with its own tuned gains (configs/TUNING.md)
"$wmr" compare configs/factorial/*.yaml --plants analytic,mujoco --out results/runs/factorial --force > /dev/null || [ $? -eq 1 ]
# the paper's sign switching in place of tanh, as-published gains
# (every controller with a switching.type key; the others have no sign/tanh choice to ablate)
read -r -a sign_sets <<< "$(/usr/bin/python3 tools/wmr_list.py --wmr "$wmr" --set-for switching.type=sign)"
"$wmr" compare configs/paper/line.yaml configs/paper/sine.yaml --plants analytic,mujoco --out results/runs/sign --force \
  "${sign_sets[@]}" > /dev/null || [ $? -eq 1 ]  # a failed run is a result
# the zoo of robots (models/robots/), the paper's scenarios scaled to each (tools/report_robots.py)
"$wmr" compare configs/examples/robots/*.yaml --plants analytic,mujoco --out results/runs/robots --force > /dev/null \
  || [ $? -eq 1 ]
# a sweep's failed runs are results too (exit 1, counted in the report)
# with the first protocol's benchmark gains, the verdict's (not the base scenario's own)
"$wmr" sweep configs/sweeps/paper-robustness.yaml --overlay configs/tuning/benchmark.yaml \
  --out results/runs/sweep-paper-robustness || [ $? -eq 1 ]
# sensor noise x actuation delay x sign/tanh, every controller, and the observer fed the applied
# torque under delay (the report's "noise and delay")
for nd in noise-delay noise-delay-extended noise-delay-observer; do
  "$wmr" sweep "configs/sweeps/$nd.yaml" --out "results/runs/sweep-$nd" > /dev/null || [ $? -eq 1 ]
done
# the scripts read the controllers (order, colours) from `$wmr list --json`
/usr/bin/python3 tools/plots.py "$runs" --out results/figures --wmr "$wmr" --force
/usr/bin/python3 tools/sweep_plots.py results/runs/sweep-paper-robustness --out results/figures/robustness-boxplots.png \
  --wmr "$wmr" --force
if [ -d results/runs/sweep-paper-robustness-realistic ]; then
  /usr/bin/python3 tools/sweep_plots.py results/runs/sweep-paper-robustness-realistic \
    --out results/figures/robustness-boxplots-realistic.png --wmr "$wmr" --force
fi
# --force: the committed report, its figures and the README's verdict line are this job's outputs
/usr/bin/python3 tools/report.py "$runs" --wmr "$wmr" --out results/README.md --readme README.md --page results/index.html --force \
  --sweep results/runs/sweep-paper-robustness \
  --factorial results/runs/factorial --sign results/runs/sign \
  --noise results/runs/sweep-noise-delay results/runs/sweep-noise-delay-extended results/runs/sweep-noise-delay-observer \
  --suite results/runs/test-suite ${seed_suites[@]:+--suite-seeds "${seed_suites[@]}"} --suite-cells "${cell_suites[@]}" \
  --robots results/runs/robots "${verdict_args[@]}"
/usr/bin/python3 tools/report_ahftsmc.py --wmr "$wmr" --out results/ahftsmc.md --force
echo
echo "Report:  $here/results/README.md (figures in results/figures/, controller detail in results/ahftsmc.md)"
echo "Page:    $here/results/index.html (the leaderboard: open it in a browser, no server needed)"
echo "Runs:    $here/$runs/<scenario>/<plant>/<controller>/{timeseries.csv,metrics.json,scenario.yaml}"
echo "Video:   $here/$runs/paper-sine/mujoco/ahftsmc/video.mp4 (and paper-line; analytic ghost drawn translucent)"
