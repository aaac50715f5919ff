#!/usr/bin/env bash
# The main job: set up (packages, build), then run the paper's two scenarios and print where
# the results went. Usage: tools/run.sh
set -euo pipefail
here="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
cd "$here"
tools/setup.sh
wmr="${BUILD_DIR:-build}/wmr"
out=results/runs
for scenario in line sine; do
  for controller in hsmc ahftsmc; do
    "$wmr" run "configs/paper/$scenario.yaml" --controller "$controller" --plant analytic \
      --out "$out/paper-$scenario-$controller-analytic" --force
  done
done
/usr/bin/python3 tools/report_ahftsmc.py --wmr "$wmr"
echo
echo "Report:  $here/results/ahftsmc.md"
echo "Results: $here/$out/<scenario>-<controller>-<plant>/{timeseries.csv,metrics.json,scenario.yaml}"
