"""Another local process on the loopback: writes the same datagrams to a UDP port every 2 ms, from its own
socket (so from another address than the link's partner), until stopped. The hijack tests of both sides use it."""

from __future__ import annotations

import os
import socket
import threading

GARBAGE = (b"\x00garbage\xfd\x02\x00", os.urandom(64))


class Spoofer(threading.Thread):
    def __init__(self, target, frames):
        super().__init__(daemon=True)
        self.target, self.sent = target, 0
        self.datagrams = [*GARBAGE, *(bytes(f) for f in frames)]
        self.sock = socket.socket(socket.AF_INET, socket.SOCK_DGRAM)
        self.sock.bind(("127.0.0.1", 0))
        self._done = threading.Event()

    def run(self):
        while not self._done.wait(0.002):
            for d in self.datagrams:
                self.sock.sendto(d, self.target)
                self.sent += 1

    def stop(self):
        if self.is_alive():
            self._done.set()
            self.join(timeout=5)
        self.sock.close()
