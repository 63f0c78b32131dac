#!/bin/sh
# `cagex render` of a run folder (issue 12): every target is drawn, not only
# the first; a deformed cage thrown far away (a fit that blew up) still gives
# pictures of the models. Needs an X display (scripts/with-display.sh).
# usage: screenshots_test.sh CAGEX_BINARY SOURCE_DIR
set -u
CAGEX=$1
SRC=$2
EX=$SRC/resources/examples
if [ ! -f "$EX/quadruped-rest.obj" ]; then echo "skip: no examples in $EX"; exit 0; fi
TMP=$(mktemp -d)
trap 'rm -rf "$TMP"' EXIT
fail=0
check() { if ! eval "$1"; then echo "FAIL: $2"; fail=1; else echo "ok: $2"; fi; }

# Two targets, each with its reference, two frames each.
"$CAGEX" run --s0 "$EX/quadruped-rest.obj" --s1 "$EX/quadruped-gallop.obj" \
  --t0 "$EX/longneck-rest.obj" --reference "$EX/longneck-gallop-reference.obj" \
  --t0 "$EX/longneck-quad-rest.obj" --reference "$EX/longneck-quad-gallop-reference.obj" \
  --frames 2 --interp arap --no-optimize --out "$TMP/two" --quiet
check "[ \$? -eq 0 ]" "run with two targets exits 0"
"$CAGEX" render "$TMP/two" > "$TMP/render.txt" 2>&1
check "[ \$? -eq 0 ]" "render of two targets exits 0: $(tail -1 "$TMP/render.txt")"
S=$TMP/two/screenshots
for f in sources target_cage transfer refined frames reference_error \
         target_cage_1 transfer_1 refined_1 frames_1 target_1_reference_error target_1_mean_curvature; do
  check "[ -s '$S/$f.png' ]" "writes $f.png"
done
# Target 1's pictures are of target 1 (the quad longneck), not copies of target 0's.
check "! cmp -s '$S/transfer.png' '$S/transfer_1.png'" "transfer_1.png differs from transfer.png"

# A fit that blew up: one deformed-cage vertex 150 diagonals away. The
# pictures frame the models (the render says the cage is clipped), so the
# transfer picture is not almost all background.
"$CAGEX" run --s0 "$EX/quadruped-rest.obj" --s1 "$EX/quadruped-gallop.obj" \
  --t0 "$EX/longneck-rest.obj" --frames 0 --no-optimize --no-refine --out "$TMP/blown" --quiet
check "[ \$? -eq 0 ]" "run for the blown-up cage exits 0"
python3 - "$TMP/blown/cage_deformed.obj" <<'PY'
import sys
p = sys.argv[1]
lines = open(p).read().splitlines()
vs = [i for i, l in enumerate(lines) if l.startswith("v ")]
xyz = [[float(x) for x in lines[i].split()[1:4]] for i in vs]
lo = [min(c[k] for c in xyz) for k in range(3)]
hi = [max(c[k] for c in xyz) for k in range(3)]
d = sum((h - l) ** 2 for h, l in zip(hi, lo)) ** 0.5
x = xyz[0]
lines[vs[0]] = "v %r %r %r" % (x[0] + 150 * d, x[1], x[2])
open(p, "w").write("\n".join(lines) + "\n")
PY
"$CAGEX" render "$TMP/blown" > "$TMP/render2.txt" 2>&1
check "[ \$? -eq 0 ]" "render with a blown-up cage exits 0: $(tail -1 "$TMP/render2.txt")"
python3 - "$TMP/blown/screenshots/transfer.png" <<'PY' || fail=1
# The share of non-background pixels: with the camera on the cage (150
# diagonals wide) the models would be a few pixels; framed, they fill a
# good part of the picture.
import struct, sys, zlib
data = open(sys.argv[1], "rb").read()
assert data[:8] == b"\x89PNG\r\n\x1a\n"
pos, idat, w, h, ct = 8, b"", 0, 0, 0
while pos < len(data):
    n = struct.unpack(">I", data[pos:pos + 4])[0]
    kind = data[pos + 4:pos + 8]
    body = data[pos + 8:pos + 8 + n]
    if kind == b"IHDR":
        w, h, bits, ct = struct.unpack(">IIBB", body[:10])
    elif kind == b"IDAT":
        idat += body
    pos += 12 + n
bpp = {2: 3, 6: 4}[ct]
raw = zlib.decompress(idat)
stride = w * bpp
prev = bytearray(stride)
rows = []
i = 0
for y in range(h):
    f = raw[i]; line = bytearray(raw[i + 1:i + 1 + stride]); i += 1 + stride
    for x in range(stride):
        a = line[x - bpp] if x >= bpp else 0
        b = prev[x]
        c = prev[x - bpp] if x >= bpp else 0
        if f == 1: line[x] = (line[x] + a) & 255
        elif f == 2: line[x] = (line[x] + b) & 255
        elif f == 3: line[x] = (line[x] + (a + b) // 2) & 255
        elif f == 4:
            p = a + b - c
            pa, pb, pc = abs(p - a), abs(p - b), abs(p - c)
            line[x] = (line[x] + (a if pa <= pb and pa <= pc else b if pb <= pc else c)) & 255
    rows.append(line); prev = line
fg = sum(1 for line in rows for x in range(0, stride, bpp) if min(line[x:x + 3]) < 200)
share = fg / (w * h)
print("blown-up cage: %.1f %% of transfer.png is not background" % (100 * share))
sys.exit(0 if share > 0.04 else 1)
PY
exit $fail
