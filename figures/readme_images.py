"""Small copies of figures for the README: figures/out/figNN.png -> docs/img/figNN.png.

figures/out is not in git; docs/img holds a few downscaled PNGs that are (docs/figures.md).
  readme_images.py SRC DST [WIDTH]   SRC scaled to WIDTH pixels wide (700 by default), written
                                     as a palette PNG (256 colours) at DST
Only Pillow (Debian's python3-pil) is needed.
"""
import sys
from pathlib import Path

from PIL import Image

WIDTH = 700


def shrink(src: Path, dst: Path, width: int = WIDTH) -> None:
    with Image.open(src) as img:
        img = img.convert("RGB")
        if img.width > width:
            img = img.resize((width, round(img.height * width / img.width)), Image.LANCZOS)
        small = img.quantize(colors=256, method=Image.Quantize.MEDIANCUT, dither=Image.Dither.NONE)
    dst.parent.mkdir(parents=True, exist_ok=True)
    tmp = dst.with_name(dst.name + ".tmp")
    small.save(tmp, format="PNG", optimize=True)
    tmp.replace(dst)
    print(f"wrote {dst} ({small.width} x {small.height}, {dst.stat().st_size // 1024} KiB)")


def main(argv):
    if len(argv) not in (2, 3):
        print(__doc__, file=sys.stderr)
        return 2
    shrink(Path(argv[0]), Path(argv[1]), int(argv[2]) if len(argv) == 3 else WIDTH)
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
