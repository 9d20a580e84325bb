#!/bin/sh
# Runs binpick bench on the shipped dataset, opens its HTML report in Debian's headless
# Chromium and checks that it renders: the parsed DOM holds every SVG, plot dot and table
# of the file, and the screenshot is not blank.
#   bench_report_browser_test.sh BINPICK SOURCE_DIR OUT_DIR
# Exits 77 (CTest SKIP_RETURN_CODE) only when no chromium is installed.
set -eu
binpick=$1
src=$2
out=$3

browser=""
for name in chromium chromium-browser; do
  if command -v "$name" >/dev/null 2>&1; then
    browser=$(command -v "$name")
    break
  fi
done
if [ -z "$browser" ]; then
  echo "SKIP: chromium is not installed (apt-get install chromium); the report was not opened in a browser"
  exit 77
fi
fail() {
  echo "FAIL: $*"
  exit 1
}

rm -rf "$out"
mkdir -p "$out"
"$binpick" bench --cell "$src/robots/platform1.cell.yaml" --scans "$src/benchmarks/data/platform1/test" \
  --planners RRTConnect,PRM --budget-ms 300 --quiet --report "$out/bench.html" >"$out/bench.txt" ||
  fail "binpick bench failed: $(cat "$out/bench.txt")"
profile=$(mktemp -d)
trap 'rm -rf "$profile"' EXIT
run_browser() {
  timeout 120 "$browser" --headless --no-sandbox --disable-gpu --disable-dev-shm-usage --no-first-run \
    --disable-background-networking --disable-component-update --disable-sync --disable-extensions \
    --hide-scrollbars --user-data-dir="$profile" "$@" "file://$out/bench.html"
}
run_browser --dump-dom >"$out/dom.html" 2>"$out/chromium_dom.log" || fail "chromium --dump-dom failed (see $out/chromium_dom.log)"
grep -q -F '</html>' "$out/dom.html" || fail "the dumped DOM is incomplete"
for pattern in '<svg ' 'class="dot"' 'class="box"' '<table'; do
  in_file=$(grep -o -F -- "$pattern" "$out/bench.html" | wc -l | tr -d ' ')
  in_dom=$(grep -o -F -- "$pattern" "$out/dom.html" | wc -l | tr -d ' ')
  echo "$pattern: $in_file in the file, $in_dom in the DOM"
  [ "$in_file" -gt 0 ] || fail "the report has no $pattern"
  [ "$in_file" -eq "$in_dom" ] || fail "the browser parsed $in_dom of $in_file $pattern elements"
done
run_browser --window-size=1100,2600 --screenshot="$out/bench.png" >"$out/chromium_shot.log" 2>&1 ||
  fail "chromium --screenshot failed (see $out/chromium_shot.log)"
size=$(wc -c <"$out/bench.png" | tr -d ' ')
echo "screenshot: $size bytes"
[ "$size" -gt 60000 ] || fail "the screenshot is only $size bytes: nearly blank"
