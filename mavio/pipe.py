"""An in-process message pipe: two ends that hand pymavlink message objects to each other, no bytes.

The software Pixhawk is the HIL peer of the plant's bridge inside one process through it — the same bridge
code as for a real PX4 on TCP or serial, without packing and parsing each message twice. An end has the
:class:`~.endpoint.Endpoint` interface the bridge uses (``send``, ``poll``, ``next_message``, ``fileno``,
``stats``, ``close``).
"""

from __future__ import annotations

from collections import deque
from typing import Callable

from .framing import FrameStats


class InProcessLink:
    """One end of the pipe; ``send`` delivers to the other end at once.

    If the other end has a ``handler`` the message is handed to it synchronously (so a lockstep peer answers
    before ``send`` returns); otherwise it waits in the other end's inbox for ``poll``.
    """

    def __init__(self) -> None:
        self.peer: InProcessLink | None = None
        self.handler: Callable | None = None
        self.inbox: deque = deque()
        self.stats = FrameStats()

    @staticmethod
    def pair() -> tuple["InProcessLink", "InProcessLink"]:
        a, b = InProcessLink(), InProcessLink()
        a.peer, b.peer = b, a
        return a, b

    def send(self, msg) -> None:
        self.stats.frames_out += 1
        peer = self.peer
        peer.stats.frames_in += 1
        if peer.handler is not None:
            peer.handler(msg)
        else:
            peer.inbox.append(msg)

    def fileno(self) -> None:
        return None

    def poll(self) -> list:
        out = list(self.inbox)
        self.inbox.clear()
        return out

    def next_message(self):
        return self.inbox.popleft() if self.inbox else None

    def close(self) -> None:
        pass
