"""A GIF written frame by frame: each frame goes to the file as soon as it is drawn.

matplotlib's ``PillowWriter`` (and Pillow's ``save_all``) keep every frame in memory until
the end; :class:`GifStream` holds one. Frame delays are whole centiseconds (the GIF unit),
chosen so that the delays add up to the requested times exactly: frame ``k`` is shown from
``round(100 t_k)`` cs to ``round(100 t_{k+1})`` cs, so a run of 14 s plays in 14 s.
"""

from __future__ import annotations

import numpy as np


class GifStream:
    """Write a looping GIF to ``handle`` (a binary file), one frame per :meth:`add`.

    Parameters
    ----------
    handle : binary file
    times : array_like, shape (frames + 1,)
        Playback time (s) at which each frame starts, and the end of the last one.
    """

    def __init__(self, handle, times):
        self.handle = handle
        cs = np.round(100.0 * (np.asarray(times, dtype=float) - float(times[0]))).astype(int)
        self.delays = np.maximum(np.diff(cs), 1)  # centiseconds, at least 1
        self.count = 0

    def add(self, rgb) -> None:
        """Append a frame (a PIL image, or an array of shape (h, w, 3 or 4), uint8)."""
        from PIL import GifImagePlugin, Image

        im = rgb if isinstance(rgb, Image.Image) else Image.fromarray(np.asarray(rgb))
        im = im.convert("RGB").convert("P", palette=Image.Palette.ADAPTIVE, colors=256)
        delay = int(self.delays[min(self.count, len(self.delays) - 1)]) * 10  # ms
        if self.count == 0:
            header, _ = GifImagePlugin.getheader(im, None, {"loop": 0, "duration": delay})
            self.handle.write(b"".join(header))
        data = GifImagePlugin.getdata(im, (0, 0), duration=delay, include_color_table=True)
        self.handle.write(b"".join(data))
        self.handle.flush()
        self.count += 1

    def close(self) -> None:
        """End the file (the GIF trailer)."""
        self.handle.write(b";")
        self.handle.flush()

    @property
    def seconds(self) -> float:
        """Playing time of the frames written so far."""
        return float(np.sum(self.delays[: self.count])) / 100.0
