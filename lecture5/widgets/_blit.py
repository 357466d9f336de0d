"""Fast redraws for widget figures: cached backgrounds (blitting) and a quick PNG encoder."""

from __future__ import annotations

import numpy as np

__all__ = ["encode_png", "blit_refresh", "agg_refresh"]


def encode_png(rgb: np.ndarray, level: int = 1) -> bytes:
    """Encode an (H, W, 3) uint8 image as PNG: no row filters, zlib at ``level``.

    About four times faster than Pillow's encoder on figure-sized frames (Pillow
    tries every row filter), at the same file size for flat-coloured plots.
    """
    import struct
    import zlib

    h, w, _ = rgb.shape
    raw = np.empty((h, 1 + 3 * w), dtype=np.uint8)
    raw[:, 0] = 0  # filter type "None" on every row
    raw[:, 1:] = rgb.reshape(h, 3 * w)

    def chunk(tag, data):
        return struct.pack(">I", len(data)) + tag + data + struct.pack(">I", zlib.crc32(tag + data) & 0xFFFFFFFF)

    header = struct.pack(">IIBBBBB", w, h, 8, 2, 0, 0, 0)  # 8-bit RGB
    return (b"\x89PNG\r\n\x1a\n" + chunk(b"IHDR", header)
            + chunk(b"IDAT", zlib.compress(raw.tobytes(), level)) + chunk(b"IEND", b""))


def blit_refresh(fig, image, moving, dpi: int = 80, freeze_layout: bool = False):
    """A faster ``image.refresh``: render the still parts once, then redraw only ``moving``.

    The figure is drawn once by Agg without the ``moving`` artists (they are
    marked animated) and that background is cached. Each refresh restores the
    background, draws the moving artists over it and encodes the PNG. After a
    change to a still artist call ``refresh.rebackground()`` and then
    ``refresh()``, or ``refresh.refresh_all()`` for both. The figure's layout
    must not change afterwards: with ``freeze_layout`` the layout engine
    (constrained layout) is switched off after the first full draw, so the
    positions it chose stay put while moving artists (a title) change size.
    """
    from matplotlib.backends.backend_agg import FigureCanvasAgg

    fig.set_dpi(dpi)
    canvas = FigureCanvasAgg(fig)
    for artist in moving:
        artist.set_animated(True)
    cache = {}

    def rebackground():
        canvas.draw()
        if freeze_layout:
            fig.set_layout_engine("none")  # keep the positions the layout engine chose
        cache["background"] = canvas.copy_from_bbox(fig.bbox)

    def refresh():
        canvas.restore_region(cache["background"])
        for artist in moving:
            fig.draw_artist(artist)
        image.value = encode_png(np.asarray(canvas.buffer_rgba())[..., :3])

    def refresh_all():
        rebackground()
        refresh()

    rebackground()
    refresh()
    refresh.rebackground = rebackground
    refresh.refresh_all = refresh_all
    return refresh


def agg_refresh(fig, image, dpi: int = 90):
    """An ``image.refresh`` that re-renders the whole figure with Agg and :func:`encode_png`.

    For figures whose changes are scattered (recoloured patches), where a
    cached background would not help; still skips ``savefig``'s overhead.
    """
    from matplotlib.backends.backend_agg import FigureCanvasAgg

    fig.set_dpi(dpi)
    canvas = FigureCanvasAgg(fig)

    def refresh():
        canvas.draw()
        image.value = encode_png(np.asarray(canvas.buffer_rgba())[..., :3])

    refresh()
    return refresh
