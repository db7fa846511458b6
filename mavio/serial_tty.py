"""Serial transport on POSIX ``termios`` — no pyserial needed (pymavlink's ``mavserial`` would need it).

Opens the device raw (8N1, no flow control, no echo, no line discipline), sets the baud through termios and
reads with ``select``. It works the same on a USB CDC port (``/dev/ttyACM0``: the baud is then ignored by the
device), a UART (``/dev/ttyS*``, ``/dev/ttyAMA0``) and a pseudo-terminal (which the tests use).
"""

from __future__ import annotations

import errno
import os
import select
import termios
import time

from .errors import TransportError
from .transport import Transport
from .url import LinkUrl

_CHUNK = 4096  # a read: ~45 ms of a 921600-baud line


def _baud_constant(url: LinkUrl) -> int:
    const = getattr(termios, f"B{url.baud}", None)
    if const is None:
        raise TransportError(f"{url.text}: baud {url.baud} is not supported by termios here")
    return const


def configure_raw(fd: int, baud_const: int) -> None:
    """Raw 8N1 mode, reads return what is there (VMIN 0, VTIME 0), in and out speed ``baud_const``."""
    iflag, oflag, cflag, lflag, _ispeed, _ospeed, cc = termios.tcgetattr(fd)
    iflag &= ~(termios.IGNBRK | termios.BRKINT | termios.PARMRK | termios.ISTRIP | termios.INLCR
               | termios.IGNCR | termios.ICRNL | termios.IXON | termios.IXOFF | termios.IXANY)
    oflag &= ~termios.OPOST
    lflag &= ~(termios.ECHO | termios.ECHONL | termios.ICANON | termios.ISIG | termios.IEXTEN)
    cflag &= ~(termios.CSIZE | termios.PARENB | termios.CSTOPB | getattr(termios, "CRTSCTS", 0))
    cflag |= termios.CS8 | termios.CREAD | termios.CLOCAL
    cc = list(cc)
    cc[termios.VMIN] = 0
    cc[termios.VTIME] = 0
    termios.tcsetattr(fd, termios.TCSANOW, [iflag, oflag, cflag, lflag, baud_const, baud_const, cc])


class SerialTransport(Transport):
    """A serial device opened with ``os.open`` and configured with termios. A device that goes away (EIO:
    unplugged, a pty whose master closed) raises :class:`~.errors.TransportError`."""

    def __init__(self, url: LinkUrl, write_timeout_s: float = 1.0):
        super().__init__(url)
        self.write_timeout_s = write_timeout_s
        baud_const = _baud_constant(url)
        try:
            self.fd = os.open(url.device, os.O_RDWR | os.O_NOCTTY | os.O_NONBLOCK)
        except OSError as exc:
            raise TransportError(f"{url.text}: cannot open serial device {url.device}: {exc.strerror}") from exc
        try:
            configure_raw(self.fd, baud_const)
            termios.tcflush(self.fd, termios.TCIOFLUSH)
        except termios.error as exc:
            os.close(self.fd)
            raise TransportError(f"{url.text}: {url.device} is not a serial port: {exc}") from exc

    def fileno(self) -> int:
        return self.fd

    def _read_once(self) -> bytes:
        try:
            return os.read(self.fd, _CHUNK)
        except BlockingIOError:
            return b""
        except OSError as exc:
            if exc.errno == errno.EIO:  # pty master closed, USB device unplugged
                raise TransportError(f"{self.url.text}: device went away (EIO)") from exc
            raise TransportError(f"{self.url.text}: read failed: {exc.strerror}") from exc

    def read(self, timeout_s: float) -> bytes:
        data = self._read_once()
        if data or timeout_s <= 0.0:
            return data
        ready, _, _ = select.select([self.fd], [], [], timeout_s)
        return self._read_once() if ready else b""

    def write(self, data: bytes) -> None:
        view = memoryview(data)
        deadline = time.monotonic() + self.write_timeout_s
        while view:
            try:
                n = os.write(self.fd, view)
                view = view[n:]
            except BlockingIOError:
                remaining = deadline - time.monotonic()
                if remaining <= 0.0:
                    self.stats.dropped_writes += 1  # the peer does not read: drop the rest of this frame
                    return
                select.select([], [self.fd], [], remaining)
            except OSError as exc:
                raise TransportError(f"{self.url.text}: write failed: {exc.strerror}") from exc

    def close(self) -> None:
        if not self.closed:
            super().close()
            os.close(self.fd)

    def describe(self) -> str:
        return f"{self.url} (serial {self.url.device} at {self.url.baud} baud)"
