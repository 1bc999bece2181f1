#!/usr/bin/env python3
"""Side-by-side renders of the smooth face (issue 16): before and after.

    python3 tools/before-after.py [OUTDIR]     (default: target/before-after)

"Before" is the method and the models as they were before the sixth-order
option (commit f5edb89: order 4, a = 1, james and mediapipe-canonical as
committed then); "after" is today's built-in models at the default options.
For each face and each look (plain, textured) one sheet: rows neutral,
smile, mouth-open, eyes-closed; columns before and after at yaw 0, 35 and
90. The expressions are today's designs on both sides. Needs the release
CLI (`cargo build --release`) and Pillow.
"""

import subprocess
import sys
import tempfile
from pathlib import Path

from PIL import Image, ImageDraw

BEFORE = "f5edb89"
FACES = ("james", "mediapipe-canonical")
EXPRESSIONS = ("neutral", "smile", "mouth-open", "eyes-closed")
YAWS = (0, 35, 90)
SIZE = 320

root = Path(__file__).resolve().parent.parent
pdeface = root / "target" / "release" / "pdeface"
out = Path(sys.argv[1]) if len(sys.argv) > 1 else root / "target" / "before-after"
out.mkdir(parents=True, exist_ok=True)
if not pdeface.exists():
    sys.exit(f"{pdeface} is missing: run `cargo build --release` first")


def render(png: Path, model: str, expression: str, yaw: int, look: str, old: dict) -> Image.Image:
    args = [str(pdeface), "render", "--size", str(SIZE), "--yaw", str(yaw), "--background", "#262626"]
    args += ["--expression", "" if expression == "neutral" else expression, "-o", str(png)]
    if old:
        args += ["--model", old["json"], "--order", "4", "--a", "1"]
        if look == "textured":
            args += ["--texture", old["jpg"]]
    else:
        args += ["--model", model]
    if look == "plain":
        args.append("--plain")
    subprocess.run(args, check=True, capture_output=True)
    return Image.open(png).convert("RGB")


with tempfile.TemporaryDirectory() as work:
    work = Path(work)
    for face in FACES:
        old = {}
        for ext in ("json", "jpg"):
            path = work / f"{face}.{ext}"
            blob = subprocess.run(
                ["git", "-C", str(root), "show", f"{BEFORE}:src/face/models/{face}/{face}.{ext}"],
                check=True,
                capture_output=True,
            ).stdout
            path.write_bytes(blob)
            old[ext] = str(path)
        for look in ("plain", "textured"):
            sheet = Image.new("RGB", (SIZE * 2 * len(YAWS), SIZE * len(EXPRESSIONS) + 24), (38, 38, 38))
            draw = ImageDraw.Draw(sheet)
            for c, (yaw, side) in enumerate((y, s) for y in YAWS for s in ("before", "after")):
                draw.text((c * SIZE + 8, 6), f"{side}  yaw {yaw}", fill=(230, 230, 230))
                for r, expression in enumerate(EXPRESSIONS):
                    png = work / f"{side}-{face}-{expression}-{yaw}-{look}.png"
                    image = render(png, face, expression, yaw, look, old if side == "before" else {})
                    sheet.paste(image, (c * SIZE, 24 + r * SIZE))
                    if c == 0:
                        draw.text((8, 24 + r * SIZE + 8), expression, fill=(230, 230, 230))
            path = out / f"{face}-{look}.png"
            sheet.save(path)
            print(f"wrote {path}")
