#!/usr/bin/env python3
"""Browser check of treadwear's HTML reports (run by .ci/run).

For every given page: headless Chromium loads it (exit code 0, a
screenshot that is not blank, no console message: the pages have no
script, so any console output is an error), every inline SVG figure is
well-formed XML with drawn content, every inline image decodes, and
nothing is fetched from the network.

usage: browser_check.py CHROMIUM PAGE.html [PAGE.html ...]
"""
import base64
import os
import re
import subprocess
import sys
import tempfile
import xml.etree.ElementTree as ET


def check_page(chromium, page):
    errors = []
    html = open(page, encoding="utf-8").read()
    # No network: only the SVG namespace URL may appear.
    for url in re.findall(r'(?:src|href)="(https?://[^"]+)"', html):
        errors.append(f"external resource {url}")
    # The outermost <svg> elements (panels nest <svg> inside <svg>).
    svgs, depth, start = [], 0, 0
    for m in re.finditer(r"<svg\b|</svg>", html):
        if m.group(0) == "</svg>":
            depth -= 1
            if depth == 0:
                svgs.append(html[start:m.end()])
        else:
            if depth == 0:
                start = m.start()
            depth += 1
    for k, svg in enumerate(svgs):
        try:
            root = ET.fromstring(svg)
        except ET.ParseError as e:
            errors.append(f"figure {k + 1}: SVG is not well-formed: {e}")
            continue
        drawn = [el for el in root.iter() if el.tag.split("}")[-1] in ("polyline", "polygon", "circle", "path", "line")]
        if not drawn:
            errors.append(f"figure {k + 1}: SVG draws nothing")
    images = re.findall(r'src="data:image/(png|jpeg);base64,([^"]+)"', html)
    for k, (kind, data) in enumerate(images):
        raw = base64.b64decode(data)
        magic = b"\x89PNG" if kind == "png" else b"\xff\xd8"
        if not raw.startswith(magic) or len(raw) < 1000:
            errors.append(f"image {k + 1}: not a valid {kind}")
    with tempfile.TemporaryDirectory() as tmp:
        shot = os.path.join(tmp, "shot.png")
        cmd = [
            chromium, "--headless", "--no-sandbox", "--disable-gpu", "--disable-quic",
            "--no-first-run", "--disable-background-networking", "--disable-component-update",
            "--disable-sync", f"--user-data-dir={tmp}/profile", "--enable-logging=stderr", "--v=0",
            "--window-size=1200,2400", f"--screenshot={shot}", "file://" + os.path.abspath(page),
        ]
        r = subprocess.run(cmd, capture_output=True, text=True, timeout=120)
        if r.returncode != 0:
            errors.append(f"chromium exited {r.returncode}: {r.stderr[-500:]}")
        for line in r.stderr.splitlines():
            if "CONSOLE" in line:
                errors.append(f"console: {line.strip()}")
        if not os.path.exists(shot) or os.path.getsize(shot) < 20000:
            errors.append("the screenshot is missing or blank")
    return len(svgs), len(images), errors


def main():
    if len(sys.argv) < 3:
        print(__doc__)
        return 2
    chromium, pages = sys.argv[1], sys.argv[2:]
    bad = 0
    for p in pages:
        n_svg, n_img, errors = check_page(chromium, p)
        status = "ok" if not errors else "FAILED"
        print(f"browser check {p}: {n_svg} figures, {n_img} images: {status}")
        for e in errors:
            print(f"  {e}")
        bad += bool(errors)
    return 1 if bad else 0


if __name__ == "__main__":
    sys.exit(main())
