"""Progress bars for ``progress=True``: tqdm when it is installed, else a
plain text line on stderr redrawn in place."""

from __future__ import annotations

import sys
import time
from typing import Any, Callable, Optional, Tuple

Callback = Callable[[int, int], Any]


class _TextBar:
    """``rodgas: run 42% (1234/2900 steps) 3.1 s`` on stderr, at most 5 times a second."""

    def __init__(self, desc: str) -> None:
        self.desc = desc
        self.t0 = time.monotonic()
        self.last = 0.0
        self.shown = False

    def __call__(self, done: int, total: int) -> None:
        now = time.monotonic()
        if now - self.last < 0.2 and done < total:
            return
        self.last = now
        pct = 100.0 * done / total if total else 100.0
        sys.stderr.write(
            f"\r{self.desc} {pct:5.1f}% ({done}/{total} steps) {now - self.t0:.1f} s"
        )
        sys.stderr.flush()
        self.shown = True

    def close(self) -> None:
        if self.shown:
            sys.stderr.write("\n")
            sys.stderr.flush()


class _TqdmBar:
    def __init__(self, tqdm: Any, desc: str) -> None:
        self.bar = tqdm(desc=desc, unit="step", unit_scale=True, total=None)

    def __call__(self, done: int, total: int) -> None:
        if self.bar.total != total:
            self.bar.total = total
        self.bar.update(done - self.bar.n)

    def close(self) -> None:
        self.bar.close()


def make(progress: Any, desc: str) -> Tuple[Optional[Callback], Callable[[], None]]:
    """The callback to hand to the extension and a function closing the bar.

    ``progress`` is False/None (no bar), True (tqdm if importable, else a
    text line) or a callable ``f(done, total)`` used as it is.
    """
    if progress is None or progress is False:
        return None, lambda: None
    if progress is True:
        try:
            from tqdm.auto import tqdm
        except ImportError:
            bar: Any = _TextBar(desc)
        else:
            bar = _TqdmBar(tqdm, desc)
        return bar, bar.close
    if callable(progress):
        return progress, lambda: None
    raise TypeError(
        f"progress must be True, False, None or a callable f(done, total), got {type(progress).__name__}"
    )
