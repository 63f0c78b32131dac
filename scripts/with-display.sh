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
# Qt wants a private runtime folder; without one (a root shell, CI) it warns
# on every start ("XDG_RUNTIME_DIR not set"): make one for this command.
runtime=""
if [ -z "${XDG_RUNTIME_DIR:-}" ]; then
  runtime="$(mktemp -d)"
  chmod 700 "$runtime"
  export XDG_RUNTIME_DIR="$runtime"
fi
status=0
"$@" || status=$?
if [ -n "$started" ]; then kill "$started" 2>/dev/null || true; wait "$started" 2>/dev/null || true; fi
if [ -n "$runtime" ]; then rm -rf "$runtime"; fi
exit $status
