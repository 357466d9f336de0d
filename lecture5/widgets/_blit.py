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


def _agg_canvas(fig, dpi: int, freeze_layout: bool):
    """An Agg canvas for ``fig`` at ``dpi``, and a ``draw()`` that renders all of it.

    With ``freeze_layout`` the layout engine (constrained layout) is switched off
    after the first full draw, so the positions it chose stay put afterwards.
    """
    from matplotlib.backends.backend_agg import FigureCanvasAgg

    fig.set_dpi(dpi)
    canvas = FigureCanvasAgg(fig)

    def draw():
        canvas.draw()
        if freeze_layout:
            fig.set_layout_engine("none")

    return canvas, draw


def _png(canvas) -> bytes:
    return encode_png(np.asarray(canvas.buffer_rgba())[..., :3])


def blit_refresh(fig, image, moving, dpi: int = 80, freeze_layout: bool = False, occasional=()):
    """A faster ``image.refresh``: render the still parts once, then redraw only ``moving``.

    The figure is drawn once by Agg without the ``moving`` and ``occasional``
    artists (they are marked animated); the ``occasional`` ones are drawn over
    it and the result is cached as the background. Each refresh restores the
    background, draws the moving artists over it (lowest ``zorder`` first, as a
    full draw would) and encodes the PNG. After a change to an occasional
    artist (the hallway's start tile) call ``refresh.rebase()`` before
    ``refresh()``; after a change to a still one ``refresh.refresh_all()``.
    ``refresh.full_refresh()`` renders everything from scratch without the
    cache (to compare against). The layout must not change afterwards: pass
    ``freeze_layout`` for a figure with a layout engine, so that moving
    artists (a title) can change size without moving the axes.
    """
    canvas, draw = _agg_canvas(fig, dpi, freeze_layout)
    moving = sorted(moving, key=lambda artist: artist.get_zorder())
    occasional = sorted(occasional, key=lambda artist: artist.get_zorder())
    for artist in (*moving, *occasional):
        artist.set_animated(True)
    cache = {}

    def blit(region, artists):
        canvas.restore_region(region)
        for artist in artists:
            fig.draw_artist(artist)

    def rebase():
        blit(cache["still"], occasional)
        cache["background"] = canvas.copy_from_bbox(fig.bbox)

    def rebackground():
        draw()
        cache["still"] = canvas.copy_from_bbox(fig.bbox)
        rebase()

    def refresh():
        blit(cache["background"], moving)
        image.value = _png(canvas)

    def refresh_all():
        rebackground()
        refresh()

    def full_refresh():
        for artist in (*moving, *occasional):
            artist.set_animated(False)
        try:
            draw()
            image.value = _png(canvas)
        finally:
            for artist in (*moving, *occasional):
                artist.set_animated(True)

    refresh_all()
    refresh.rebase, refresh.refresh_all, refresh.full_refresh = rebase, refresh_all, full_refresh
    return refresh


def agg_refresh(fig, image, dpi: int = 90, freeze_layout: bool = False):
    """An ``image.refresh`` that re-renders the whole figure with Agg and :func:`encode_png`.

    For figures whose changes are scattered (recoloured patches), where a
    cached background would not help; still skips ``savefig``'s overhead.
    """
    canvas, draw = _agg_canvas(fig, dpi, freeze_layout)

    def refresh():
        draw()
        image.value = _png(canvas)

    refresh()
    refresh.refresh_all = refresh.full_refresh = refresh
    refresh.rebase = lambda: None  # nothing is cached
    return refresh
