#!/usr/bin/env bash
# Renders DIR/report.html in headless Chromium and saves DIR/report_screenshot.png, so a
# person can check at a glance that the self-contained report displays (tables, inlined
# figures). Installs chromium with apt-get if it is missing (needs root or sudo).
# Usage: scripts/check-report-html.sh DIR [WIDTHxHEIGHT]   (default 1200x3000)
set -euo pipefail
if [ $# -lt 1 ]; then
  echo "usage: $0 DIR [WIDTHxHEIGHT]" >&2
  exit 2
fi
dir=$(cd "$1" && pwd)
size=${2:-1200x3000}
html="$dir/report.html"
if [ ! -s "$html" ]; then
  echo "check-report-html: $html: missing or empty (run: noisevsl report $1)" >&2
  exit 2
fi
# The report must not fetch anything: no external scripts, styles or images.
if grep -Eq '<(link|script)\b|src="(https?:)?//' "$html"; then
  echo "check-report-html: $html: refers to external resources" >&2
  exit 1
fi
browser=""
for b in chromium chromium-browser google-chrome; do
  if command -v "$b" >/dev/null 2>&1; then browser=$b; break; fi
done
if [ -z "$browser" ]; then
  SUDO=""
  [ "$(id -u)" -eq 0 ] || SUDO="sudo"
  echo "check-report-html: installing chromium"
  $SUDO apt-get update -qq
  DEBIAN_FRONTEND=noninteractive $SUDO apt-get install -y -qq --no-install-recommends chromium fonts-dejavu-core
  browser=chromium
fi
profile=$(mktemp -d)
trap 'rm -rf "$profile"' EXIT
out="$dir/report_screenshot.png"
rm -f "$out"
timeout 120 "$browser" --headless --no-sandbox --disable-gpu --disable-quic --no-first-run \
  --disable-background-networking --disable-component-update --disable-sync \
  --user-data-dir="$profile" --screenshot="$out" --window-size="${size/x/,}" \
  "file://$html" >/dev/null 2>&1 || true
if [ ! -s "$out" ]; then
  echo "check-report-html: $browser wrote no screenshot" >&2
  exit 1
fi
echo "check-report-html: wrote $out ($(stat -c %s "$out") bytes)"
