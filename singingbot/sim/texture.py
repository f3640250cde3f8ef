"""Paint the skin texture in the canonical mesh's UV space: skin, lips, brows, eyeliner, nostrils.

Deterministic (no randomness): the same mesh gives the same PNG bytes.
"""

from pathlib import Path

import numpy as np
from PIL import Image, ImageDraw, ImageFilter

from singingbot.sim import face_regions as fr

SKIN_RGB = (224, 180, 154)
LIP_RGB = (176, 78, 82)
LIP_INNER_RGB = (140, 52, 60)
BROW_RGB = (62, 40, 28)
LINER_RGB = (40, 26, 22)
BLUSH_RGB = (214, 140, 130)
BROW_DROP = (4.0, 8.0)
"""How far the painted brows sit below the canonical brow landmarks, (outer end, inner end), in texture
pixels at 512 px (~24 px per cm of face): the canonical brows read as half raised to MediaPipe."""


def paint_skin(uv: np.ndarray, size: int = 512) -> Image.Image:
    """Return the RGB skin texture, ``size`` x ``size`` pixels.

    Parameters
    ----------
    uv : np.ndarray, shape (468, 2)
        Canonical UVs in [0, 1]; u left-to-right, v top-to-bottom of the image.
    size : int
        Texture width and height in pixels.
    """
    px = uv * (size - 1)

    def pts(ids: tuple[int, ...]) -> list[tuple[float, float]]:
        return [(float(px[i, 0]), float(px[i, 1])) for i in ids]

    img = Image.new("RGB", (size, size), SKIN_RGB)
    # Blush on the cheeks (soft, wide).
    blush = Image.new("L", (size, size), 0)
    bd = ImageDraw.Draw(blush)
    for i in (330, 101):
        cx, cy = px[i]
        r = 0.055 * size
        bd.ellipse((cx - r, cy - r * 0.7, cx + r, cy + r * 0.7), fill=70)
    blush = blush.filter(ImageFilter.GaussianBlur(0.03 * size))
    img = Image.composite(Image.new("RGB", img.size, BLUSH_RGB), img, blush)
    # Sharp features on a mask layer, then a light blur so edges are soft but defined.
    feat = Image.new("RGB", (size, size), SKIN_RGB)
    mask = Image.new("L", (size, size), 0)
    fd, md = ImageDraw.Draw(feat), ImageDraw.Draw(mask)
    lips = pts(fr.LIP_OUTER_UPPER) + pts(tuple(reversed((61,) + fr.LIP_OUTER_LOWER + (291,))))
    fd.polygon(lips, fill=LIP_RGB)
    md.polygon(lips, fill=255)
    inner = pts(fr.LIP_INNER)
    fd.line(inner + inner[:1], fill=LIP_INNER_RGB, width=max(2, size // 128))
    md.line(inner + inner[:1], fill=255, width=max(2, size // 128))
    drop = np.linspace(BROW_DROP[0], BROW_DROP[1], len(fr.BROW_UPPER["l"])) * size / 512
    for s in ("l", "r"):
        upper_b = [(x, y + d) for (x, y), d in zip(pts(fr.BROW_UPPER[s]), drop, strict=True)]
        lower_b = [(x, y + d) for (x, y), d in zip(pts(fr.BROW_LOWER[s]), drop, strict=True)]
        brow = upper_b + list(reversed(lower_b))
        fd.polygon(brow, fill=BROW_RGB)
        md.polygon(brow, fill=255)
        upper = pts(fr.EYE_UPPER[s])
        lower = pts((fr.EYE_UPPER[s][0],) + fr.EYE_LOWER[s] + (fr.EYE_UPPER[s][-1],))
        fd.line(upper, fill=LINER_RGB, width=max(3, size // 110))
        md.line(upper, fill=255, width=max(3, size // 110))
        fd.line(lower, fill=(110, 70, 60), width=max(1, size // 256))
        md.line(lower, fill=200, width=max(1, size // 256))
        nostril = px[list(fr.NOSTRIL[s])]
        cx, cy = nostril.mean(axis=0)
        rx, ry = 0.012 * size, 0.007 * size
        fd.ellipse((cx - rx, cy - ry, cx + rx, cy + ry), fill=(90, 50, 45))
        md.ellipse((cx - rx, cy - ry, cx + rx, cy + ry), fill=230)
    mask = mask.filter(ImageFilter.GaussianBlur(size / 400))
    feat = feat.filter(ImageFilter.GaussianBlur(size / 600))
    return Image.composite(feat, img, mask)


def write_skin_texture(uv: np.ndarray, path: Path, size: int = 512) -> Path:
    """Paint and save the texture as PNG (no metadata, so the bytes are reproducible)."""
    path.parent.mkdir(parents=True, exist_ok=True)
    paint_skin(uv, size).save(path, format="PNG", optimize=True)
    return path
