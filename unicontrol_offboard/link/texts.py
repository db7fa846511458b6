"""The vehicle's texts: STATUSTEXT (253) reassembled and kept (MAVSDK's ``Telemetry.status_text``).

PX4 explains refusals and failsafes in STATUSTEXT. A text longer than 50 characters comes in 50-character
chunks sharing a non-zero ``id``, the last one shorter (MAVLink 2 extension fields); they are joined here.
"""

from __future__ import annotations

import collections
import time
from typing import Callable

from pymavlink.dialects.v20 import common as mavlink

from .interface import VehicleText

_CHUNK = 50  # characters of STATUSTEXT.text
_MAX_OPEN_CHUNKS = 8  # texts being reassembled at once: a lost last chunk must not pile up


class VehicleTexts:
    """Owns the received texts (``entries``, newest last, the last 100) and the chunks being joined."""

    def __init__(self, core, maxlen: int = 100):
        self._stats = core.stats
        self.entries: collections.deque[VehicleText] = collections.deque(maxlen=maxlen)
        self.on_text: Callable[[VehicleText], None] | None = None  # e.g. print them as they come
        self._chunks: dict[int, list[str]] = {}
        core.subscribe(mavlink.MAVLINK_MSG_ID_STATUSTEXT, self._on_statustext)

    def since(self, t_monotonic: float) -> tuple[str, ...]:
        """The texts that arrived at or after ``t_monotonic`` (``time.monotonic``)."""
        return tuple(e.text for e in self.entries if e.time_s >= t_monotonic)

    def _on_statustext(self, msg, arrival_ns: int) -> None:
        text = msg.text if isinstance(msg.text, str) else bytes(msg.text).decode("utf-8", "replace")
        text = text.split("\0", 1)[0]
        chunk_id = getattr(msg, "id", 0) or 0
        if chunk_id:
            if chunk_id not in self._chunks and len(self._chunks) >= _MAX_OPEN_CHUNKS:
                del self._chunks[next(iter(self._chunks))]
            parts = self._chunks.setdefault(chunk_id, [])
            parts.append(text)
            if len(text) >= _CHUNK:
                return  # more to come
            text = "".join(self._chunks.pop(chunk_id))
        entry = VehicleText(time.monotonic(), int(msg.severity), text)
        self.entries.append(entry)
        self._stats.statustexts_in += 1
        if self.on_text is not None:
            self.on_text(entry)
