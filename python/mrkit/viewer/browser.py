"""Headless Chromium driven over the DevTools protocol: open a page, wait, take screenshots.

Used by the browser tests and by the script that makes the documentation's screenshots
(``python -m mrkit.viewer.screenshots``). The protocol is spoken over one WebSocket with the
``websockets`` package (a dependency of viser), so nothing beyond Debian's ``chromium`` is
needed. WebGL runs in software (SwiftShader), as on a machine without a GPU.
"""

from __future__ import annotations

import io
import itertools
import json
import os
import shutil
import subprocess
import tempfile
import time
import urllib.request
from pathlib import Path
from typing import Any

import numpy as np
from numpy.typing import NDArray

__all__ = ["find_chromium", "Browser", "image_array", "drawn_fraction", "changed_fraction"]

CANDIDATES = ("chromium", "chromium-browser", "google-chrome", "google-chrome-stable")


def find_chromium() -> str | None:
    """The Chromium executable: ``$MRKIT_CHROMIUM``, else the first of ``CANDIDATES`` on the
    PATH, else ``None``."""
    env = os.environ.get("MRKIT_CHROMIUM")
    if env:
        return env if shutil.which(env) else None
    for name in CANDIDATES:
        path = shutil.which(name)
        if path:
            return path
    return None


class Browser:
    """One headless Chromium with one page (``width`` x ``height`` CSS pixels).

    >>> from mrkit.viewer.browser import Browser
    >>> with Browser() as b:                       # doctest: +SKIP
    ...     b.open("http://127.0.0.1:8080/")
    ...     png = b.screenshot()
    """

    def __init__(
        self,
        width: int = 960,
        height: int = 720,
        executable: str | None = None,
        timeout: float = 60.0,
    ) -> None:
        from websockets.sync.client import connect

        exe = executable or find_chromium()
        if exe is None:
            raise FileNotFoundError(
                "no Chromium found (install Debian's chromium package, or set MRKIT_CHROMIUM)"
            )
        self._profile = tempfile.mkdtemp(prefix="mrkit-chromium-")
        self._proc = subprocess.Popen(
            [
                exe,
                "--headless",
                "--no-sandbox",  # root in containers and CI
                "--remote-debugging-port=0",
                "--remote-debugging-address=127.0.0.1",
                f"--user-data-dir={self._profile}",
                "--use-angle=swiftshader",
                "--enable-unsafe-swiftshader",
                "--ignore-gpu-blocklist",
                "--no-first-run",
                "--no-default-browser-check",
                "--hide-scrollbars",
                "--mute-audio",
                f"--window-size={width},{height}",
                "about:blank",
            ],
            stdin=subprocess.DEVNULL,
            stdout=subprocess.DEVNULL,
            stderr=subprocess.DEVNULL,
        )
        self._ids = itertools.count(1)
        try:
            port = self._devtools_port(timeout)
            with urllib.request.urlopen(f"http://127.0.0.1:{port}/json/list", timeout=10) as r:
                targets = json.load(r)
            page = next(t for t in targets if t.get("type") == "page")
            self._ws: Any = connect(
                page["webSocketDebuggerUrl"], max_size=None, open_timeout=timeout
            )
            self.call("Page.enable")
            self.call(
                "Emulation.setDeviceMetricsOverride",
                width=width,
                height=height,
                deviceScaleFactor=1,
                mobile=False,
            )
        except BaseException:
            self.close()
            raise

    def _devtools_port(self, timeout: float) -> int:
        marker = Path(self._profile) / "DevToolsActivePort"
        deadline = time.monotonic() + timeout
        while time.monotonic() < deadline:
            if self._proc.poll() is not None:
                raise RuntimeError(f"chromium exited with code {self._proc.returncode}")
            if marker.exists():
                first = marker.read_text().splitlines()[:1]
                if first and first[0].strip().isdigit():
                    return int(first[0])
            time.sleep(0.05)
        raise TimeoutError("chromium did not open its DevTools port")

    def call(self, method: str, timeout: float = 60.0, **params: Any) -> dict[str, Any]:
        """Send one DevTools command and return its result (events in between are dropped)."""
        i = next(self._ids)
        self._ws.send(json.dumps({"id": i, "method": method, "params": params}))
        deadline = time.monotonic() + timeout
        while True:
            msg = json.loads(self._ws.recv(timeout=max(deadline - time.monotonic(), 0.01)))
            if msg.get("id") == i:
                if "error" in msg:
                    raise RuntimeError(f"{method}: {msg['error']}")
                result: dict[str, Any] = msg.get("result", {})
                return result

    def evaluate(self, expression: str) -> Any:
        """The value of a JavaScript expression in the page."""
        r = self.call("Runtime.evaluate", expression=expression, returnByValue=True)
        return r.get("result", {}).get("value")

    def open(self, url: str, settle: float = 1.0, timeout: float = 60.0) -> None:
        """Load ``url`` and wait until it has a WebGL canvas, then ``settle`` more seconds."""
        self.call("Page.navigate", url=url)
        deadline = time.monotonic() + timeout
        while time.monotonic() < deadline:
            if self.evaluate("document.querySelectorAll('canvas').length > 0") is True:
                break
            time.sleep(0.2)
        else:
            raise TimeoutError(f"{url}: no canvas after {timeout} s")
        time.sleep(settle)

    def hide_panels(self) -> None:
        """Hide everything drawn over the 3D canvas (control panel, notifications)."""
        self.evaluate(
            "(() => { const s = document.createElement('style');"
            " s.textContent = '.mantine-Paper-root, .mantine-Notification-root,"
            " .mantine-Notifications-root { display: none !important; }';"
            " document.head.appendChild(s); return true; })()"
        )

    def screenshot(self) -> bytes:
        """A PNG of the page as it is now."""
        import base64

        r = self.call("Page.captureScreenshot", format="png")
        return base64.b64decode(r["data"])

    def close(self) -> None:
        ws = getattr(self, "_ws", None)
        if ws is not None:
            try:
                ws.close()
            except Exception:  # pragma: no cover - the browser may be gone already
                pass
            self._ws = None
        if self._proc.poll() is None:
            self._proc.terminate()
            try:
                self._proc.wait(timeout=10)
            except subprocess.TimeoutExpired:  # pragma: no cover
                self._proc.kill()
                self._proc.wait()
        shutil.rmtree(self._profile, ignore_errors=True)

    def __enter__(self) -> Browser:
        return self

    def __exit__(self, *exc: object) -> None:
        self.close()


def image_array(png: bytes) -> NDArray[np.uint8]:
    """A PNG as an (h, w, 3) uint8 array (Pillow, which matplotlib brings)."""
    from PIL import Image

    with Image.open(io.BytesIO(png)) as im:
        return np.asarray(im.convert("RGB"))


def drawn_fraction(img: NDArray[np.uint8], tol: int = 12) -> float:
    """The fraction of pixels that differ from the image's most common colour (the background)
    by more than ``tol`` in some channel: 0 for a blank canvas.

    >>> import numpy as np
    >>> from mrkit.viewer.browser import drawn_fraction
    >>> img = np.full((10, 10, 3), 255, np.uint8); img[:2, :5] = 0
    >>> drawn_fraction(img)
    0.1
    """
    flat = img.reshape(-1, 3).astype(np.int16)
    colours, counts = np.unique(flat, axis=0, return_counts=True)
    bg = colours[np.argmax(counts)]
    return float(np.mean(np.any(np.abs(flat - bg) > tol, axis=1)))


def changed_fraction(a: NDArray[np.uint8], b: NDArray[np.uint8], tol: int = 12) -> float:
    """The fraction of pixels whose colour differs by more than ``tol`` between two images."""
    if a.shape != b.shape:
        raise ValueError(f"images of different sizes: {a.shape} and {b.shape}")
    d = np.abs(a.astype(np.int16) - b.astype(np.int16))
    return float(np.mean(np.any(d > tol, axis=-1)))
