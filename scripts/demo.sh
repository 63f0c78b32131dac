#!/usr/bin/env bash
# The main job on the bundled example: installs what is missing, builds, runs
# the whole pipeline (align, joint cage, coordinates, fit, transfer, detail
# optimisation, 3 geodesic frames, screenshots, the animation as .glb and .ogv)
# on the project's own example
# creatures, the quad-dominant and the open target too, writes the example's
# report (HTML and PDF), a comparison of MVC and GC and a study ranking 12
# configurations (cagex study), and then opens the
# desktop application on the same example. Results go to the folder named
# (default: out/demo). Without a usable display (or with CI set) the window is
# run once under Xvfb to a screenshot instead, and the way to open it is printed.
set -euo pipefail
top="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
build="${CAGEX_BUILD_DIR:-$top/build}"
out="${1:-$top/out/demo}"
"$top/scripts/build.sh"
cagex="$build/app/cagex"
gui="$build/app/cage-explorer/cage-explorer"
ex="$top/resources/examples"
display="$top/scripts/with-display.sh"

mkdir -p "$out"
run() {  # run NAME TARGET REFERENCE [extra options]
  local name=$1 target=$2 reference=$3
  shift 3
  echo "== cagex run: quadruped-rest -> quadruped-gallop onto $target"
  "$display" "$cagex" run --s0 "$ex/quadruped-rest.obj" --s1 "$ex/quadruped-gallop.obj" \
    --t0 "$ex/$target" --reference "$ex/$reference" \
    --optimize --frames 3 --interp geodesic --screenshots --out "$out/$name" "$@"
}
# The first run's animation (T0, the geodesic frames, T_op) leaves the tool
# as glTF (Blender imports it: README, "Opening the animation in Blender")
# and as an Ogg Theora video.
run longneck longneck-rest.obj longneck-gallop-reference.obj \
  --export-gltf "$out/longneck.glb" --export-video "$out/longneck.ogv" --fps 4
run longneck-quad longneck-quad-rest.obj longneck-quad-gallop-reference.obj --edges
run longneck-open longneck-open-rest.obj longneck-open-gallop-reference.obj

echo "== cagex report: the example's report (HTML and PDF), and MVC against GC"
"$display" "$cagex" report "$out/longneck" --out "$out/longneck/report.html" --pdf "$out/longneck/report.pdf"
"$display" "$cagex" run --s0 "$ex/quadruped-rest.obj" --s1 "$ex/quadruped-gallop.obj" \
  --t0 "$ex/longneck-rest.obj" --reference "$ex/longneck-gallop-reference.obj" \
  --optimize --frames 3 --interp geodesic --coords gc --out "$out/longneck-gc" --quiet
"$display" "$cagex" report "$out/longneck" "$out/longneck-gc" --title "MVC (longneck) against GC (longneck-gc)" \
  --out "$out/mvc-vs-gc.html" --pdf "$out/mvc-vs-gc.pdf"

echo "== cagex study: 12 configurations (coordinates x cage x regulariser) ranked, one recommended"
"$display" "$cagex" study --s0 "$ex/quadruped-rest.obj" --s1 "$ex/quadruped-gallop.obj" \
  --t0 "$ex/longneck-rest.obj" --reference "$ex/longneck-gallop-reference.obj" \
  --coords mvc,gc --cage box,joint:20,joint:40 --regularizer linear,smoothness --regularize 0.1 \
  --no-local-cages --no-refine --no-optimize --frames 0 --out "$out/study" --pdf "$out/study/study.pdf" 2>/dev/null  # prints the recommendation

echo "== results: $out/{longneck,longneck-quad,longneck-open}/ (meshes, metrics.json, screenshots/)"
echo "   animation: $out/longneck.glb (glTF 2.0, shape keys), $out/longneck.ogv (video)"
echo "   report: $out/longneck/report.{html,pdf}; MVC against GC: $out/mvc-vs-gc.{html,pdf}"
echo "   study: $out/study/study.{html,pdf} (ranking, pictures), $out/study/runs/ (one run folder per configuration)"
if [ -z "${CI:-}" ] && [ -n "${DISPLAY:-}" ] && xdpyinfo >/dev/null 2>&1 && [ -t 0 ]; then
  echo "== opening cage-explorer on the bundled example"
  exec "$gui" --example
fi
echo "== cage-explorer on the bundled example (no interactive display: one run under Xvfb)"
"$display" "$gui" --example --quit-after-run --screenshot-window "$out/cage-explorer.png"
echo "   window screenshot: $out/cage-explorer.png"
echo "   to use the window: run scripts/demo.sh from a desktop session, or"
echo "   $gui --example   (under X; on a headless machine: xvfb-run -a -s '-screen 0 1280x1024x24' ...)"
