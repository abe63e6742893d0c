"""Shared helpers: the repository root and the `rodgas` command-line binary
(the Python-vs-CLI tests compare against it). scripts/test passes the binary
as RODGAS_BIN; otherwise target/release/rodgas is used."""

from __future__ import annotations

import os
import subprocess
from pathlib import Path
from typing import List, Tuple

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
