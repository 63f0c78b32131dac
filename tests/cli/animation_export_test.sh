#!/bin/sh
# A source sequence through `cagex run` and its animation out of the tool
# (issue 14): glTF imported by a real client (headless Blender), a video
# decoded by ffprobe, a mesh sequence; `cagex export` of the run folder.
# A part whose tool is not installed (blender, ffprobe, an X display) says
# "skip: ..." and the rest still runs.
# usage: animation_export_test.sh CAGEX_BINARY SOURCE_DIR
set -u
CAGEX=$1
SRC=$2
EX=$SRC/resources/examples
TMP=$(mktemp -d)
trap 'rm -rf "$TMP"' EXIT
fail=0
check() { if ! eval "$1"; then echo "FAIL: $2"; fail=1; else echo "ok: $2"; fi; }

# A three-frame sequence (rest, gallop, rest) onto the quad target: quads
# stay quads in the run's frames, the glTF is triangulated.
"$CAGEX" run --s0 "$EX/quadruped-rest.obj" --s1 "$EX/quadruped-rest.obj" "$EX/quadruped-gallop.obj" \
  "$EX/quadruped-rest.obj" --t0 "$EX/longneck-quad-rest.obj" --no-optimize --out "$TMP/run" \
  --export-gltf "$TMP/anim.glb" --export-meshes "$TMP/meshes" --mesh-format ply --fps 24 --quiet
check "[ \$? -eq 0 ]" "sequence run with exports exits 0"
for f in T0.obj sequence_000.obj sequence_001.obj sequence_002.obj metrics.json; do
  check "[ -s '$TMP/run/$f' ]" "writes $f"
done
check "[ -s '$TMP/anim.glb' ]" "writes anim.glb"
check "[ -s '$TMP/meshes/frame_0002.ply' ] && [ ! -e '$TMP/meshes/frame_0003.ply' ]" "writes three PLY frames"
q0=$(grep -c '^f [^ ]* [^ ]* [^ ]* [^ ]*$' "$EX/longneck-quad-rest.obj")
q1=$(grep -c '^f [^ ]* [^ ]* [^ ]* [^ ]*$' "$TMP/run/sequence_001.obj")
check "[ '$q0' -gt 0 ] && [ '$q0' -eq '$q1' ]" "quad faces kept in the sequence ($q0 -> $q1)"
python3 - "$TMP/run/metrics.json" <<'PY' || fail=1
import json, sys
m = json.load(open(sys.argv[1]))
s = m["sequence"]
assert s["frames"] == 3, s["frames"]
assert s["seconds_per_frame"] > 0
tc = s["temporal_coherence"]
assert tc["source_acceleration_rms"] > 0 and tc["ratio"] > 0, tc
# Frame 2 is the rest pose again: the fit gives back the rest cage.
assert s["fit_residual_relative"][2] < 1e-9, s["fit_residual_relative"]
print("ok: metrics.json sequence: %d frames, %.4f s/frame, coherence ratio %.3f" % (s["frames"], s["seconds_per_frame"], tc["ratio"]))
PY

# cagex export of the run folder: .gltf + .bin, and the same frames.
"$CAGEX" export "$TMP/run" --gltf "$TMP/again.gltf" --key-interpolation step --quiet
check "[ \$? -eq 0 ] && [ -s '$TMP/again.gltf' ] && [ -s '$TMP/again.bin' ]" "cagex export writes .gltf and .bin"
"$CAGEX" export "$TMP/run" --gltf "$TMP/x.fbx" 2>"$TMP/err"
check "[ \$? -eq 2 ] && grep -q 'x.fbx: a glTF file ends in .glb or .gltf' '$TMP/err'" "a wrong extension is refused"
"$CAGEX" export "$TMP/nowhere" --gltf "$TMP/y.glb" 2>"$TMP/err"
check "[ \$? -ne 0 ] && grep -q 'nowhere: not a run folder' '$TMP/err'" "a folder that is no run is refused"
"$CAGEX" run --s0 "$EX/quadruped-rest.obj" --s1 "$TMP/none_%03d.obj" --t0 "$EX/longneck-rest.obj" \
  --out "$TMP/bad" 2>"$TMP/err"
check "[ \$? -eq 2 ] && grep -q 'none_%03d.obj: no file matches' '$TMP/err'" "a pattern without files is refused"
# A frame range: frames 1 to 2 of the three, renumbered from 0; a range
# outside the animation names it and the frame count.
"$CAGEX" export "$TMP/run" --meshes "$TMP/range" --first-frame 1 --last-frame 2 --quiet
check "[ \$? -eq 0 ] && cmp -s '$TMP/range/frame_0000.obj' '$TMP/run/sequence_001.obj' && cmp -s '$TMP/range/frame_0001.obj' '$TMP/run/sequence_002.obj' && [ ! -e '$TMP/range/frame_0002.obj' ]" "--first-frame 1 --last-frame 2 writes frames 1 and 2"
"$CAGEX" export "$TMP/run" --gltf "$TMP/r.glb" --first-frame 2 --last-frame 5 2>"$TMP/err"
check "[ \$? -ne 0 ] && grep -q 'frames 2 to 5: the animation has 3 frames' '$TMP/err' && [ ! -e '$TMP/r.glb' ]" "a range outside the animation is refused"
check "[ -z \"\$(ls -A '$TMP' | grep '^\\.')\" ]" "no temporary file is left beside the exports"

# Blender, the tool users open the result in.
if command -v blender >/dev/null 2>&1; then
  for f in anim.glb again.gltf; do
    blender -b --factory-startup --python-exit-code 1 --python "$SRC/tests/cli/blender_check_gltf.py" -- "$TMP/$f" 24 \
      "$TMP/run/T0.obj" "$TMP/run/sequence_000.obj" "$TMP/run/sequence_001.obj" "$TMP/run/sequence_002.obj" \
      >"$TMP/blender.log" 2>&1
    rc=$?
    grep -E '^(ok|FAIL)' "$TMP/blender.log"
    check "[ $rc -eq 0 ]" "Blender imports $f with the right object, shape keys, frames and positions"
    [ $rc -eq 0 ] || tail -20 "$TMP/blender.log"
  done
else
  echo "skip: blender is not installed (apt-get install blender): the glTF import by Blender is not tested"
fi

# Video (needs an X display, as the screenshots): Ogg Theora through VTK, MP4 through ffmpeg.
if [ -n "${DISPLAY:-}" ] && command -v ffprobe >/dev/null 2>&1; then
  for v in anim.ogv anim.mp4; do
    "$CAGEX" export "$TMP/run" --video "$TMP/$v" --video-size 320 --fps 12 --quiet
    check "[ \$? -eq 0 ] && [ -s '$TMP/$v' ]" "writes $v"
    info=$(ffprobe -v error -count_frames -select_streams v:0 -show_entries stream=nb_read_frames,width,height \
      -of csv=p=0 "$TMP/$v")
    check "[ '$info' = '320,240,3' ]" "$v decodes to 3 frames of 320x240 ($info)"
    # A middle frame is not blank: the model is drawn on the white background.
    ffmpeg -v error -y -i "$TMP/$v" -vf "select=eq(n\\,1)" -frames:v 1 -f rawvideo -pix_fmt gray "$TMP/f1.gray"
    python3 - "$TMP/f1.gray" <<'PY' || fail=1
import sys
d = open(sys.argv[1], "rb").read()
assert len(d) == 320 * 240, len(d)
dark = sum(1 for b in d if b < 200)
assert dark > 0.02 * len(d), "frame 1 is blank: %d dark pixels" % dark
print("ok: frame 1 is not blank (%.1f %% of pixels drawn)" % (100.0 * dark / len(d)))
PY
  done
else
  echo "skip: no X display or no ffprobe: the video export is not tested"
fi
exit $fail
