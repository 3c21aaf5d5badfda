"""Fixtures of the recording tests: small CSV tables written by hand."""

from __future__ import annotations

from pathlib import Path

import pytest


@pytest.fixture
def write_csv(tmp_path: Path):
    """Write ``lines`` (strings) as a CSV file and return its path."""

    def write(lines: list[str], name: str = "run.csv") -> Path:
        path = tmp_path / name
        path.write_text("\n".join(lines) + "\n", encoding="utf-8")
        return path

    return write
