"""Headless Chromium driven over the DevTools protocol: open a page, wait for a condition, screenshot.

``--dump-dom`` with a virtual-time budget (as tests/integration/test_docs_browser.py uses) ends
after a load-dependent number of animation frames, sometimes one; a page that animates needs
real time and a poll, so this speaks the protocol over its WebSocket (``websockets``).
"""

from __future__ import annotations

import base64
import itertools
import json
import os
import re
import signal
import subprocess
import tempfile
import threading
import time
from collections.abc import Callable, Iterator
from contextlib import contextmanager
from typing import Any

import httpx
from websockets.sync.client import ClientConnection, connect

from tests.system_tools import system_tool

WIDTH, HEIGHT = 960, 540
FLAGS = [
    "--headless",
    "--no-sandbox",
    "--disable-gpu",
    # WebGL in software: SwiftShader, which Chromium no longer picks by itself.
    "--use-angle=swiftshader",
    "--enable-unsafe-swiftshader",
    "--disable-background-networking",
    "--disable-component-update",
    "--disable-sync",
    "--no-first-run",
    f"--window-size={WIDTH},{HEIGHT}",
    "--remote-debugging-port=0",
]


class Page:
    """One tab: ``evaluate`` JavaScript, ``wait_for`` a value, ``screenshot`` PNG bytes."""

    def __init__(self, socket: ClientConnection) -> None:
        self._socket = socket
        self._ids = itertools.count(1)

    def call(self, method: str, **params: Any) -> dict[str, Any]:
        ident = next(self._ids)
        self._socket.send(json.dumps({"id": ident, "method": method, "params": params}))
        while True:
            message = json.loads(self._socket.recv(timeout=120))
            if message.get("id") == ident:
                if "error" in message:
                    raise RuntimeError(f"{method}: {message['error']}")
                result: dict[str, Any] = message["result"]
                return result

    def goto(self, url: str) -> None:
        self.call("Page.navigate", url=url)

    def evaluate(self, expression: str) -> Any:
        result = self.call("Runtime.evaluate", expression=expression, returnByValue=True)
        return result["result"].get("value")

    def wait_for(self, expression: str, done: Callable[[Any], bool], timeout_s: float = 90.0) -> Any:
        """Poll ``expression`` until ``done(value)``; the last value either way."""
        deadline = time.monotonic() + timeout_s
        value = None
        while time.monotonic() < deadline:
            value = self.evaluate(expression)
            if done(value):
                break
            time.sleep(0.2)
        return value

    def screenshot(self) -> bytes:
        return base64.b64decode(self.call("Page.captureScreenshot", format="png")["data"])


@contextmanager
def chromium_page() -> Iterator[Page]:
    """A fresh headless Chromium (own profile) and its first tab; both closed afterwards."""
    browser = system_tool("chromium", "chromium-browser", install="apt-get install chromium")
    with tempfile.TemporaryDirectory(prefix="chromium-profile-", ignore_cleanup_errors=True) as profile:
        # Its own process group: the renderer and GPU processes end with the browser.
        process = subprocess.Popen(
            [browser, *FLAGS, f"--user-data-dir={profile}", "about:blank"],
            stdout=subprocess.DEVNULL,
            stderr=subprocess.PIPE,
            text=True,
            start_new_session=True,
        )
        try:
            assert process.stderr is not None
            port = None
            deadline = time.monotonic() + 60
            lines = []
            while port is None and time.monotonic() < deadline:
                line = process.stderr.readline()
                if not line and process.poll() is not None:
                    break
                lines.append(line)
                match = re.search(r"DevTools listening on ws://127\.0\.0\.1:(\d+)/", line)
                port = int(match.group(1)) if match else None
            assert port is not None, "Chromium did not start:\n" + "".join(lines[-30:])
            # Keep reading its log, or a full pipe would stall it.
            threading.Thread(target=process.stderr.read, daemon=True).start()
            targets = httpx.get(f"http://127.0.0.1:{port}/json/list", timeout=30).json()
            page = next(t for t in targets if t["type"] == "page")
            with connect(page["webSocketDebuggerUrl"], max_size=64 * 1024 * 1024) as socket:
                tab = Page(socket)
                # The viewport itself, not the window (whose frame headless Chromium subtracts).
                tab.call(
                    "Emulation.setDeviceMetricsOverride",
                    width=WIDTH,
                    height=HEIGHT,
                    deviceScaleFactor=1,
                    mobile=False,
                )
                yield tab
        finally:
            os.killpg(process.pid, signal.SIGTERM)
            try:
                process.wait(timeout=30)
            except subprocess.TimeoutExpired:
                os.killpg(process.pid, signal.SIGKILL)
                process.wait()
