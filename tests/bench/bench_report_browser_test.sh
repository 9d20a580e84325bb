#!/bin/sh
# Runs binpick bench on the shipped dataset, opens its HTML report in Debian's headless
# Chromium and checks that it renders (../html_in_browser.sh): the parsed DOM holds every
# SVG, plot dot and table of the file, and the screenshot is not blank.
#   bench_report_browser_test.sh BINPICK SOURCE_DIR OUT_DIR
# Exits 77 (CTest SKIP_RETURN_CODE) only when no chromium is installed.
set -eu
binpick=$1
src=$2
out=$3
here=$(cd "$(dirname "$0")" && pwd)
rm -rf "$out"
mkdir -p "$out"
if ! "$binpick" bench --cell "$src/robots/platform1.cell.yaml" --scans "$src/benchmarks/data/platform1/test" \
  --planners RRTConnect,PRM --budget-ms 300 --quiet --report "$out/bench.html" >"$out/bench.txt"; then
  echo "FAIL: binpick bench failed: $(cat "$out/bench.txt")"
  exit 1
fi
"$here/../html_in_browser.sh" "$out/bench.html" "$out" 1100,2600 60000 '<svg ' 'class="dot"' 'class="box"' '<table'
