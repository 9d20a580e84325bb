#!/bin/sh
# Opens an HTML report in Debian's headless Chromium and checks that it renders: the
# parsed DOM holds as many of each given fixed string (an element's start) as the file,
# and the screenshot (OUT_DIR/page.png, WIDTHxHEIGHT) is larger than MIN_BYTES (a blank
# page compresses to almost nothing). Shared by the bench and the experiment reports.
#   html_in_browser.sh HTML OUT_DIR WIDTH,HEIGHT MIN_BYTES PATTERN...
# Exits 77 (CTest SKIP_RETURN_CODE) only when no chromium is installed.
set -eu
html=$1
out=$2
window=$3
min_bytes=$4
shift 4

fail() {
  echo "FAIL: $*"
  exit 1
}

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
[ -s "$html" ] || fail "no report at $html"
mkdir -p "$out"
profile=$(mktemp -d)
trap 'rm -rf "$profile"' EXIT

# No network, no first-run or background services: the report must render on its own.
run_browser() {
  timeout 120 "$browser" --headless --no-sandbox --disable-gpu --disable-dev-shm-usage --disable-quic --no-first-run \
    --disable-background-networking --disable-component-update --disable-sync --disable-extensions \
    --hide-scrollbars --user-data-dir="$profile" "$@" "file://$html"
}

# Occurrences of a fixed string in a file.
occurrences() { grep -o -F -- "$1" "$2" | wc -l | tr -d ' '; }

run_browser --dump-dom >"$out/dom.html" 2>"$out/chromium_dom.log" || fail "chromium --dump-dom failed (see $out/chromium_dom.log)"
grep -q -F '</html>' "$out/dom.html" || fail "the dumped DOM is incomplete"
for pattern in "$@"; do
  in_file=$(occurrences "$pattern" "$html")
  in_dom=$(occurrences "$pattern" "$out/dom.html")
  echo "$pattern: $in_file in the file, $in_dom in the DOM"
  [ "$in_file" -gt 0 ] || fail "the report has no $pattern"
  [ "$in_file" -eq "$in_dom" ] || fail "the browser parsed $in_dom of $in_file $pattern elements"
done

run_browser --window-size="$window" --screenshot="$out/page.png" >"$out/chromium_shot.log" 2>&1 ||
  fail "chromium --screenshot failed (see $out/chromium_shot.log)"
[ -s "$out/page.png" ] || fail "no screenshot written"
size=$(wc -c <"$out/page.png" | tr -d ' ')
echo "screenshot: $size bytes"
[ "$size" -gt "$min_bytes" ] || fail "the screenshot is only $size bytes: nearly blank"
