"""Shared helpers: the repository root and the `rodgas` command-line binary
(the Python-vs-CLI tests compare against it). scripts/test passes the binary
as RODGAS_BIN; otherwise target/release/rodgas is used."""

from __future__ import annotations

import os
import signal
import subprocess
import threading
import time
from pathlib import Path
from typing import Callable, List, Tuple

import pytest

ROOT = Path(__file__).resolve().parents[2]


def cli_path() -> Path:
    return Path(os.environ.get("RODGAS_BIN", ROOT / "target" / "release" / "rodgas"))


@pytest.fixture(scope="session")
def cli():
    """Run the CLI: cli(*args) -> (exit status, stdout, stderr)."""
    path = cli_path()
    if not path.exists():
        pytest.fail(f"{path} is missing: build it with `cargo build --release` (scripts/test does)")

    def run(*args: str) -> Tuple[int, str, str]:
        p = subprocess.run([str(path), *args], capture_output=True, text=True, timeout=600)
        return p.returncode, p.stdout, p.stderr

    return run


@pytest.fixture
def default_sigint():
    """Python's own SIGINT handler (it raises KeyboardInterrupt) for the
    test's duration, the previous handler restored afterwards. A Ctrl-C test
    needs it: where the test command runs with SIGINT ignored (a background
    job, nohup, some CI runners) Python starts without its handler, and
    `_thread.interrupt_main()` and `pthread_kill(SIGINT)` then do nothing.
    Skips where no handler can be installed (not the main thread)."""
    if threading.current_thread() is not threading.main_thread():
        pytest.skip("SIGINT's handler can only be set from the main thread")
    try:
        previous = signal.signal(signal.SIGINT, signal.default_int_handler)
    except (ValueError, OSError) as e:
        pytest.skip(f"cannot install Python's SIGINT handler: {e}")
    try:
        yield
    finally:
        # None: a handler set outside Python, which Python cannot restore.
        signal.signal(signal.SIGINT, signal.SIG_DFL if previous is None else previous)


def flags(**kwargs) -> List[str]:
    """Keyword arguments as CLI flags: bath_temperature=1 -> --bath-temperature 1."""
    out: List[str] = []
    for k, v in kwargs.items():
        flag = "--" + k.replace("_", "-")
        if v is True:
            out.append(flag)
        elif v is False:
            continue
        else:
            out += [flag, str(v)]
    return out


def assert_two_threads_overlap(work: Callable[[int, Callable[[int, int], None]], object]) -> None:
    """Run work(i, progress) for i = 0, 1 in two threads and check that the
    GIL was released: each thread's progress callbacks (called from inside
    its Rust call) fall while the other thread is inside its own call. With
    the GIL held, the second call could only start once the first returned."""
    calls: List[List[float]] = [[], []]
    spans: List[Tuple[float, float]] = [(0.0, 0.0), (0.0, 0.0)]

    def one(i: int) -> None:
        t = time.monotonic()
        work(i, lambda done, total: calls[i].append(time.monotonic()))
        spans[i] = (t, time.monotonic())

    threads = [threading.Thread(target=one, args=(i,)) for i in (0, 1)]
    for th in threads:
        th.start()
    for th in threads:
        th.join()
    a, b = calls
    assert len(a) >= 5 and len(b) >= 5, (len(a), len(b))
    within = lambda xs, span: sum(span[0] < x < span[1] for x in xs)
    assert within(a, spans[1]) >= 3 and within(b, spans[0]) >= 3
