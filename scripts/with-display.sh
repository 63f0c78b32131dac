#!/usr/bin/env bash
# Runs a command with an X display: the current one if it answers, otherwise
# one Xvfb (:99, 1280x1024x24, -noreset) started here and stopped afterwards.
# VTK 9.1 on Debian has no offscreen (EGL/OSMesa) path, so rendering needs X.
set -euo pipefail
if [ -n "${DISPLAY:-}" ] && xdpyinfo >/dev/null 2>&1; then
  exec "$@"
fi
display="${CAGEX_XVFB_DISPLAY:-:99}"
export DISPLAY="$display"
started=""
if ! xdpyinfo >/dev/null 2>&1; then
  Xvfb "$display" -screen 0 1280x1024x24 -noreset -nolisten tcp >/dev/null 2>&1 &
  started=$!
  for _ in $(seq 1 50); do
    xdpyinfo >/dev/null 2>&1 && break
    sleep 0.1
  done
  if ! xdpyinfo >/dev/null 2>&1; then
    echo "with-display: Xvfb did not start on $display" >&2
    exit 1
  fi
fi
export QT_QPA_PLATFORM="${QT_QPA_PLATFORM:-xcb}"
status=0
"$@" || status=$?
if [ -n "$started" ]; then kill "$started" 2>/dev/null || true; wait "$started" 2>/dev/null || true; fi
exit $status
