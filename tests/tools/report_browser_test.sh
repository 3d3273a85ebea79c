#!/usr/bin/env bash
# The study's report.html in a real browser (headless Chromium; issue 15): the page's script runs
# without a console message, every embedded figure is a PNG, the page fits 1280 px, and the
# animation moves (two screenshots at different times differ).
#   bash tests/tools/report_browser_test.sh RFEKIT_BINARY CHROMIUM WORK_DIR
set -euo pipefail
rfekit="$1" chromium="$2" work="$3"
rm -rf "$work" && mkdir -p "$work"
"$rfekit" optimize --max-evaluations 30 --no-rigid --quiet --out "$work/out" || [ $? -eq 3 ]
page="file://$work/out/report.html"
browse() {
  timeout 120 "$chromium" --headless --no-sandbox --disable-gpu --disable-dev-shm-usage --hide-scrollbars \
    --user-data-dir="$work/profile" --enable-logging=stderr --v=0 "$@" 2>"$work/browser.log"
}

# 0. A browser that cannot start at all here (no display stack, a sandbox the machine forbids)
#    is not a finding about the report: skipped (ctest's SKIP_RETURN_CODE 77) with its log.
if ! browse --dump-dom "about:blank" >/dev/null; then
  echo "report.in_browser: skipped: $chromium does not start here:" >&2
  tail -5 "$work/browser.log" >&2
  exit 77
fi

# 1. The script runs and logs nothing to the console.
browse --virtual-time-budget=2000 --dump-dom "$page" >"$work/dom.html"
if grep -q ":CONSOLE" "$work/browser.log"; then
  echo "report.html: console messages:" >&2
  grep ":CONSOLE" "$work/browser.log" >&2
  exit 1
fi
grep -q 't = [0-9.]* s' "$work/dom.html" || { echo "report.html: the animation did not start" >&2; exit 1; }

# 2. Every image is an embedded PNG (a data URI whose bytes start with the PNG signature).
/usr/bin/python3 - "$work/out/report.html" <<'PY'
import base64, re, sys
html = open(sys.argv[1], encoding="utf-8").read()
sources = re.findall(r'<img [^>]*src="([^"]+)"', html)
assert sources, "report.html has no image"
for s in sources:
    assert s.startswith("data:image/png;base64,"), s[:60]
    assert base64.b64decode(s.split(",", 1)[1])[:8] == b"\x89PNG\r\n\x1a\n", "not a PNG"
print(f"{len(sources)} embedded PNG figures")
PY

# 3. The page fits 1280 px: loaded in a 1280 px frame, nothing is wider than the frame.
cat >"$work/fit.html" <<HTML
<!DOCTYPE html><html><body style="margin:0">
<iframe id="f" src="$page" style="width:1280px;height:800px;border:0"></iframe>
<pre id="r">pending</pre>
<script>
document.getElementById('f').addEventListener('load', function () {
  const d = this.contentDocument.documentElement;
  document.getElementById('r').textContent = 'scrollWidth=' + d.scrollWidth + ' clientWidth=' + d.clientWidth;
});
</script></body></html>
HTML
browse --allow-file-access-from-files --virtual-time-budget=3000 --dump-dom "file://$work/fit.html" >"$work/fit.dom"
widths="$(grep -o 'scrollWidth=[0-9]* clientWidth=[0-9]*' "$work/fit.dom" || true)"
[ -n "$widths" ] || { echo "report.html: could not measure the page's width" >&2; exit 1; }
scroll="${widths#scrollWidth=}"; scroll="${scroll%% *}"; client="${widths##*clientWidth=}"
if [ "$scroll" -gt "$client" ]; then
  echo "report.html: wider than 1280 px ($widths)" >&2
  exit 1
fi
echo "report.html at 1280 px: $widths"

# 4. The animation moves: the whole page (1280 px wide, tall enough for all of it) at two times
# of the page's clock; only the animation changes between them.
browse --window-size=1280,9000 --virtual-time-budget=600 --screenshot="$work/early.png" "$page"
browse --window-size=1280,9000 --virtual-time-budget=3000 --screenshot="$work/late.png" "$page"
if cmp -s "$work/early.png" "$work/late.png"; then
  echo "report.html: two screenshots of the animation 2.4 s apart are identical" >&2
  exit 1
fi
echo "report.html: no console message, figures embedded, fits 1280 px, the animation moves"
