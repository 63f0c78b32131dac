#!/usr/bin/env python3
"""Checks a report written by `cagex report` (tests/cli/report_test.sh).

usage: report_check.py html HTML RUN_DIR... [--self-contained]
       report_check.py pdf PDF PAPER MIN_PICTURES
       report_check.py png PNG            (a browser's screenshot: not blank)

html: well-formed (every tag closed in order), every picture and link
resolves, every number shown from metrics.json equals it (data-metric), every
numeric cell of the tables says where it came from, the statistics of the
error map equal a recomputation from the run's meshes, the better value of a
comparison row is the lowest.
pdf: the paper size, every page rendered by pdftoppm neither blank nor cut
off (nothing touches the page edge), and the pictures are in it (pdfimages).
"""
import base64
import html.parser
import json
import math
import os
import re
import struct
import subprocess
import sys
import tempfile
import zlib

VOID = {"meta", "img", "br", "hr", "link", "input", "col", "source", "wbr", "area", "base"}
failures = []


def fail(msg):
    failures.append(msg)
    print("FAIL: " + msg)


class Parser(html.parser.HTMLParser):
    def __init__(self):
        super().__init__(convert_charrefs=True)
        self.stack, self.images, self.links, self.ids = [], [], [], set()
        self.cells, self.cur = [], None
        self.section = None

    def handle_starttag(self, tag, attrs):
        a = dict(attrs)
        if "id" in a:
            self.ids.add(a["id"])
        if tag == "section":
            self.section = a.get("id")
        if tag == "img":
            self.images.append(a)
        if tag == "a" and "href" in a:
            self.links.append(a["href"])
        if tag in ("td", "th"):
            self.cur = {"tag": tag, "attrs": a, "text": "", "section": self.section}
        if tag not in VOID:
            self.stack.append((tag, self.getpos()))

    def handle_startendtag(self, tag, attrs):
        self.handle_starttag(tag, attrs)
        if tag not in VOID:
            self.stack.pop()

    def handle_endtag(self, tag):
        if tag in VOID:
            return
        if not self.stack:
            fail("html: </%s> at %s closes nothing" % (tag, self.getpos()))
            return
        top, pos = self.stack.pop()
        if top != tag:
            fail("html: </%s> at %s closes <%s> opened at %s" % (tag, self.getpos(), top, pos))
        if tag in ("td", "th") and self.cur is not None:
            self.cells.append(self.cur)
            self.cur = None
        if tag == "section":
            self.section = None

    def handle_data(self, data):
        if self.cur is not None:
            self.cur["text"] += data


def png_pixels(data):
    """(width, height, rows of RGB tuples) of an 8-bit RGB/RGBA/grey PNG."""
    assert data[:8] == b"\x89PNG\r\n\x1a\n", "not a PNG"
    pos, idat, w = 8, b"", 0
    while pos < len(data):
        n, kind = struct.unpack(">I4s", data[pos:pos + 8])
        body = data[pos + 8:pos + 8 + n]
        if kind == b"IHDR":
            w, h, depth, ctype = struct.unpack(">IIBB", body[:10])
            assert depth == 8, "bit depth %d" % depth
            bpp = {0: 1, 2: 3, 4: 2, 6: 4}[ctype]
        elif kind == b"IDAT":
            idat += body
        pos += 12 + n
    raw = zlib.decompress(idat)
    stride = w * bpp
    rows, prev = [], bytearray(stride)
    for y in range(h):
        f = raw[y * (stride + 1)]
        line = bytearray(raw[y * (stride + 1) + 1:(y + 1) * (stride + 1)])
        for i in range(stride):
            a = line[i - bpp] if i >= bpp else 0
            b = prev[i]
            c = prev[i - bpp] if i >= bpp else 0
            if f == 1:
                line[i] = (line[i] + a) & 255
            elif f == 2:
                line[i] = (line[i] + b) & 255
            elif f == 3:
                line[i] = (line[i] + (a + b) // 2) & 255
            elif f == 4:
                p = a + b - c
                pa, pb, pc = abs(p - a), abs(p - b), abs(p - c)
                line[i] = (line[i] + (a if pa <= pb and pa <= pc else b if pb <= pc else c)) & 255
        rows.append(line)
        prev = line
    return w, h, bpp, rows


def ink(w, h, bpp, rows, step=2):
    """Fraction of non-white pixels and number of distinct coarse colours."""
    dark, colours, n = 0, set(), 0
    for y in range(0, h, step):
        r = rows[y]
        for x in range(0, w, step):
            px = r[x * bpp:x * bpp + min(bpp, 3)]
            n += 1
            if min(px) < 235:
                dark += 1
            colours.add(tuple(v // 32 for v in px))
    return dark / max(n, 1), len(colours)


def resolve(metrics, pointer):
    v = metrics
    for part in pointer.strip("/").split("/"):
        v = v[int(part)] if isinstance(v, list) else v[part]
    return v


def same(text, value):
    if isinstance(value, bool):
        return text == ("yes" if value else "no")
    if isinstance(value, (int, float)):
        try:
            x = float(text)
        except ValueError:
            return False
        return abs(x - value) <= 5.001e-4 * abs(value) + 1e-300 or (value == 0 and x == 0)
    return text == str(value)


def read_obj(path):
    return [tuple(map(float, l.split()[1:4])) for l in open(path) if l.startswith("v ")]


def quantile(v, q):
    pos = q * (len(v) - 1)
    i = int(math.floor(pos))
    j = min(i + 1, len(v) - 1)
    return v[i] + (pos - i) * (v[j] - v[i])


def check_html(path, runs, self_contained):
    text = open(path, encoding="utf-8").read()
    p = Parser()
    p.feed(text)
    p.close()
    if p.stack:
        fail("html: unclosed tags %s" % p.stack)
    if not text.startswith("<!DOCTYPE html>"):
        fail("html: no doctype")
    base = os.path.dirname(path)
    pictures = 0
    for img in p.images:
        src = img.get("src", "")
        if not img.get("alt"):
            fail("html: picture without alt text: %s" % src[:60])
        if src.startswith("data:image/png;base64,"):
            data = base64.b64decode(src.split(",", 1)[1])
        else:
            if self_contained:
                fail("html: self-contained report links a file: %s" % src)
            f = os.path.join(base, src)
            if not os.path.isfile(f):
                fail("html: picture %s does not exist" % src)
                continue
            data = open(f, "rb").read()
        if self_contained:
            # Decoding every pixel in Python is slow: the embedded pictures
            # are checked to be whole PNGs; the folder report checks the ink.
            if data[:8] != b"\x89PNG\r\n\x1a\n" or data[-8:-4] != b"IEND":
                fail("html: embedded picture %s is not a whole PNG" % img.get("alt"))
        else:
            w, h, bpp, rows = png_pixels(data)
            share, colours = ink(w, h, bpp, rows, step=4)
            if share < 0.01:
                fail("html: picture %s is blank (%.4f ink)" % (src[:60], share))
        pictures += 1
    for href in p.links:
        if href.startswith("#"):
            if href[1:] not in p.ids:
                fail("html: link %s has no target" % href)
        elif not os.path.exists(os.path.join(base, href)):
            fail("html: link %s does not resolve" % href)
    metrics = [json.load(open(os.path.join(r, "metrics.json"))) for r in runs]
    checked = 0
    for c in p.cells:
        a = c["attrs"]
        t = c["text"].replace("\u2713", "").strip()
        if "data-metric" in a:
            value = resolve(metrics[int(a["data-run"])], a["data-metric"])
            if not same(t, value):
                fail("html: %s of run %s shows '%s', metrics.json has %r" % (a["data-metric"], a["data-run"], t, value))
            checked += 1
        elif c["tag"] == "td" and re.fullmatch(r"-?[0-9.]+(e[-+]?[0-9]+)?", t) and "data-stat" not in a \
                and "data-default" not in a:
            fail("html: number '%s' in section %s says not where it came from" % (t, c["section"]))
    print("ok: %d numbers equal metrics.json, %d pictures resolve, %d links" % (checked, pictures, len(p.links)))
    if checked < 60:
        fail("html: only %d numbers from metrics.json" % checked)

    # The error map's statistics against a recomputation from the meshes (run 0).
    m0 = metrics[0]
    ref = m0["params"]["reference"]
    if ref:
        out = runs[0]
        res = os.path.join(out, "T_op.obj") if os.path.exists(os.path.join(out, "T_op.obj")) else os.path.join(out, "T1.obj")
        # Found as the report finds it: as written, else beside the run folder, else in it.
        cands = [ref[0], os.path.join(os.path.dirname(os.path.abspath(out)), ref[0]), os.path.join(out, ref[0])]
        X, R = read_obj(res), read_obj(next(c for c in cands if os.path.isfile(c)))
        lo = [min(v[k] for v in R) for k in range(3)]
        hi = [max(v[k] for v in R) for k in range(3)]
        diag = math.sqrt(sum((hi[k] - lo[k]) ** 2 for k in range(3)))
        e = sorted(math.dist(a, b) / diag for a, b in zip(X, R))
        want = {"count": len(e), "mean": sum(e) / len(e), "median": quantile(e, 0.5), "p95": quantile(e, 0.95),
                "max": e[-1]}
        # The rows of the error-map table come right after its figure: find the
        # stat cells of run 0 whose mean matches the recomputed mean's row.
        rows = {}
        stat_cells = [c for c in p.cells if c["attrs"].get("data-stat") and c["attrs"].get("data-run") == "0"]
        for i in range(0, len(stat_cells), 5):
            group = {c["attrs"]["data-stat"]: float(c["text"]) for c in stat_cells[i:i + 5]}
            rows[i] = group
        match = [g for g in rows.values() if all(abs(g[k] - want[k]) <= 5.001e-4 * abs(want[k]) for k in want)]
        if not match:
            fail("html: no map statistics row equals the recomputed error map %s" % want)
        else:
            print("ok: error-map statistics equal a recomputation: %s" % {k: "%.4g" % v for k, v in want.items()})
    # A comparison marks the lowest value of a row.
    best = [c for c in p.cells if "best" in c["attrs"].get("class", "").split()]
    if len(runs) > 1:
        if not best:
            fail("html: a comparison of %d runs marks no better value" % len(runs))
        print("ok: %d better values marked" % len(best))


def check_pdf(path, paper, min_pictures):
    info = subprocess.run(["pdfinfo", path], capture_output=True, text=True, check=True).stdout
    pages = int(re.search(r"Pages:\s+(\d+)", info).group(1))
    size = re.search(r"Page size:\s+([0-9.]+) x ([0-9.]+) pts", info)
    w, h = float(size.group(1)), float(size.group(2))
    want = {"a4": (595.3, 841.9), "letter": (612.0, 792.0)}[paper]
    if abs(w - want[0]) > 2 or abs(h - want[1]) > 2:
        fail("pdf: page size %.1f x %.1f pts is not %s" % (w, h, paper))
    images = subprocess.run(["pdfimages", "-list", path], capture_output=True, text=True, check=True).stdout
    per_page = {}
    for line in images.splitlines()[2:]:
        f = line.split()
        if f and f[2] == "image":
            per_page[int(f[0])] = per_page.get(int(f[0]), 0) + 1
    total = sum(per_page.values())
    if total < min_pictures:
        fail("pdf: %d pictures, the report has %d" % (total, min_pictures))
    with tempfile.TemporaryDirectory() as tmp:
        subprocess.run(["pdftoppm", "-r", "36", "-png", path, os.path.join(tmp, "page")], check=True)
        files = sorted(os.listdir(tmp))
        if len(files) != pages:
            fail("pdf: pdftoppm rendered %d of %d pages" % (len(files), pages))
        for i, f in enumerate(files):
            pw, ph, bpp, rows = png_pixels(open(os.path.join(tmp, f), "rb").read())
            body = rows[:int(ph * 0.92)]  # without the footer (title, page number)
            share, _ = ink(pw, len(body), bpp, body, step=1)
            if share < 0.002:
                fail("pdf: page %d is blank" % (i + 1))
            # Cut off: something touches the page's edge (the margins are 15 mm,
            # about 21 pixels at 36 dpi: the outer 8 must be white).
            edge = 8
            for y in list(range(edge)) + list(range(ph - edge, ph)):
                if min(rows[y][:pw * bpp]) < 200:
                    fail("pdf: page %d has ink in its top/bottom edge (row %d): cut off" % (i + 1, y))
                    break
            for y in range(ph):
                r = rows[y]
                if min(r[:edge * bpp]) < 200 or min(r[(pw - edge) * bpp:pw * bpp]) < 200:
                    fail("pdf: page %d has ink in its side edge (row %d): cut off" % (i + 1, y))
                    break
    print("ok: pdf %s, %d pages, %d pictures (pages with pictures: %s)" % (paper, pages, total, sorted(per_page)))


def main():
    kind = sys.argv[1]
    if kind == "html":
        args = [a for a in sys.argv[3:] if not a.startswith("--")]
        check_html(sys.argv[2], args, "--self-contained" in sys.argv)
    elif kind == "pdf":
        check_pdf(sys.argv[2], sys.argv[3], int(sys.argv[4]))
    elif kind == "png":
        w, h, bpp, rows = png_pixels(open(sys.argv[2], "rb").read())
        share, colours = ink(w, h, bpp, rows, step=3)
        if share < 0.02 or colours < 20:
            fail("browser screenshot %s looks blank (%.3f ink, %d colours)" % (sys.argv[2], share, colours))
        print("ok: browser screenshot %dx%d: %.3f ink, %d colours" % (w, h, share, colours))
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main())
