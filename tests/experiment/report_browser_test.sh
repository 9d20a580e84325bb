#!/bin/sh
# Opens a sample experiment report in Debian's headless Chromium and checks that it
# renders (../html_in_browser.sh): the parsed DOM holds every SVG element of the file,
# and a screenshot shows the plots' colours down to the bottom of the page
# (check_report_png.py).
#   report_browser_test.sh WRITE_SAMPLE_REPORT OUT_DIR
# Exits 77 (CTest SKIP_RETURN_CODE) only when no chromium is installed.
set -eu
writer=$1
out=$2
here=$(cd "$(dirname "$0")" && pwd)
rm -rf "$out"
mkdir -p "$out"
"$writer" "$out/report.html"
"$here/../html_in_browser.sh" "$out/report.html" "$out" 1200,3800 100000 \
  '<svg ' 'class="grasp"' '<polygon' 'class="density"' 'class="rate"' 'class="bar' '<table class="table1">'
python3 "$here/check_report_png.py" "$out/page.png" 3000
