"""A headless Chromium driven through its DevTools protocol on a pipe: open a page, run a script in
it, print it to PDF with a footer.

Chromium's ``--print-to-pdf`` cannot put page numbers on a page (its own header and footer are
not configurable from the command line, and it has no CSS ``@page`` margin boxes); the protocol's
``Page.printToPDF`` takes a footer template.  With ``--remote-debugging-pipe`` Chromium reads
commands from its file descriptor 3 and writes answers and events to 4, each message JSON
ended by a NUL byte -- a client of the standard library alone.  Pipes handed over as file
descriptors 3 and 4 need POSIX.

>>> _message({"id": 1, "method": "Browser.close"})
b'{"id": 1, "method": "Browser.close"}\\x00'
"""
from __future__ import annotations

import base64
import fcntl
import json
import os
import select
import subprocess
import tempfile
import time
from pathlib import Path

from ..errors import InputError


def _message(data: dict) -> bytes:
    return json.dumps(data).encode() + b"\0"


class DevToolsError(InputError):
    """Chromium did not start, did not answer in time, or refused a command."""


class Browser:
    """One headless Chromium, its pipe and one page (``with Browser(path) as b: b.open(url) …``)."""

    def __init__(self, executable: str, timeout: float = 120):
        self.executable, self.timeout = executable, timeout
        self._next, self._buffer, self._session, self._target = 0, b"", None, None

    def __enter__(self) -> "Browser":
        self._profile = tempfile.TemporaryDirectory()
        to_chromium, self._write = os.pipe()
        self._read, from_chromium = os.pipe()

        def hand_over():                    # in the child: the pipes as its descriptors 3 and 4
            high = [fcntl.fcntl(fd, fcntl.F_DUPFD, 10) for fd in (to_chromium, from_chromium)]
            os.dup2(high[0], 3)
            os.dup2(high[1], 4)

        command = [self.executable, "--headless", "--no-sandbox", "--disable-gpu", "--remote-debugging-pipe",
                   "--hide-scrollbars", "--no-first-run", "--no-default-browser-check",
                   f"--user-data-dir={self._profile.name}", "about:blank"]
        self._log = open(Path(self._profile.name) / "stderr.txt", "wb")      # read only when it fails
        try:
            self._process = subprocess.Popen(command, stdin=subprocess.DEVNULL, stdout=subprocess.DEVNULL,
                                             stderr=self._log, preexec_fn=hand_over, close_fds=False)
        except OSError as exc:
            self._close()
            raise DevToolsError(f"cannot start {self.executable}: {exc.strerror or exc}") from None
        finally:
            os.close(to_chromium)
            os.close(from_chromium)
        return self

    def __exit__(self, *exc) -> None:
        try:
            if self._process.poll() is None:
                self._write_all(_message({"id": 0, "method": "Browser.close"}))
                self._process.wait(timeout=20)
        except (OSError, subprocess.TimeoutExpired):
            self._process.kill()
            self._process.wait()
        finally:
            self._close()

    def _close(self) -> None:
        os.close(self._write)
        os.close(self._read)
        self._log.close()
        self._profile.cleanup()

    # -- the protocol --------------------------------------------------------------------------

    def _write_all(self, data: bytes) -> None:
        while data:
            data = data[os.write(self._write, data):]

    def _receive(self, deadline: float) -> dict:
        while b"\0" not in self._buffer:
            left = deadline - time.monotonic()
            ready = select.select([self._read], [], [], max(left, 0))[0] if left > 0 else []
            chunk = os.read(self._read, 1 << 20) if ready else b""
            if not chunk:
                said = Path(self._log.name).read_text(errors="replace").strip().splitlines()[-1:]
                raise DevToolsError(f"{Path(self.executable).name} did not answer"
                                    + (" in time" if not ready else " (it ended)")
                                    + (f": {said[0]}" if said else ""))
            self._buffer += chunk
        text, self._buffer = self._buffer.split(b"\0", 1)
        return json.loads(text)

    def send(self, method: str, params: dict | None = None, page: bool = True) -> dict:
        """Send a command (to the page's session unless ``page`` is false) and wait for its answer."""
        self._next += 1
        message = {"id": self._next, "method": method, "params": params or {}}
        if page and self._session:
            message["sessionId"] = self._session
        self._write_all(_message(message))
        return self._until(lambda m: m.get("id") == self._next, method)

    def _until(self, wanted, what: str) -> dict:
        deadline = time.monotonic() + self.timeout
        while True:
            answer = self._receive(deadline)
            if wanted(answer):
                if "error" in answer:
                    raise DevToolsError(f"{what}: {answer['error'].get('message', answer['error'])}")
                return answer.get("result", answer.get("params", {}))

    def open(self, url: str, width: int | None = None, media: str | None = None) -> None:
        """Open ``url`` in a new page and wait until it has loaded; ``width``: the viewport's width in
        CSS pixels; ``media``: the CSS media to lay the page out for (``print``)."""
        if self._session:                   # one page at a time: the one before is closed
            self.send("Target.closeTarget", {"targetId": self._target}, page=False)
        self._target = self.send("Target.createTarget", {"url": "about:blank"}, page=False)["targetId"]
        self._session = self.send("Target.attachToTarget", {"targetId": self._target, "flatten": True},
                                  page=False)["sessionId"]
        self.send("Page.enable")
        if width:
            self.send("Emulation.setDeviceMetricsOverride",
                      {"width": width, "height": 1000, "deviceScaleFactor": 1, "mobile": False})
        if media:
            self.send("Emulation.setEmulatedMedia", {"media": media})
        self.send("Page.navigate", {"url": url})
        self._until(lambda m: m.get("method") == "Page.loadEventFired" and m.get("sessionId") == self._session,
                    f"loading {url}")

    def evaluate(self, script: str):
        """The value of a JavaScript expression in the page (a promise is awaited); JSON-like."""
        result = self.send("Runtime.evaluate", {"expression": script, "returnByValue": True,
                                                "awaitPromise": True})
        if "exceptionDetails" in result:
            raise DevToolsError(f"the script failed: {result['exceptionDetails'].get('text', '')}")
        return result["result"].get("value")

    def pdf(self, **options) -> bytes:
        """The open page printed (``Page.printToPDF`` with ``options``)."""
        return base64.b64decode(self.send("Page.printToPDF", options)["data"])
