"""Writing output files so that nothing is ever half-written."""

from __future__ import annotations

import os
import tempfile
from collections.abc import Iterator
from contextlib import contextmanager
from pathlib import Path

import xarray as xr


@contextmanager
def atomic_output(path: str | Path) -> Iterator[Path]:
    """Yield a temporary path beside ``path``; on success rename it to ``path``.

    The temporary file gets the permissions of a normally created one (umask honoured); on an
    error it is removed and ``path`` is left as it was.
    """
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    handle, temporary = tempfile.mkstemp(dir=path.parent, prefix=f".{path.stem}.",
                                         suffix=path.suffix or ".tmp")
    os.close(handle)
    try:
        yield Path(temporary)
        mask = os.umask(0)
        os.umask(mask)
        os.chmod(temporary, 0o666 & ~mask)
        os.replace(temporary, path)
    finally:
        if os.path.exists(temporary):
            os.remove(temporary)


def compressed_encoding(data: xr.Dataset, level: int = 4) -> dict[str, dict]:
    """netCDF encoding that deflates every numeric variable (zlib with byte shuffle).

    Lossless: values read back bit for bit. Text and object variables are left as they are,
    since netCDF4 cannot deflate variable-length strings.
    """
    encoding = {}
    for name, variable in data.variables.items():
        if variable.dtype.kind in "fiub" and variable.ndim > 0:
            encoding[name] = {"zlib": True, "complevel": level, "shuffle": True}
    return encoding


def write_netcdf(data: xr.Dataset, path: str | Path) -> Path:
    """Write ``data`` to ``path`` compressed and atomically (temporary name, then rename)."""
    path = Path(path)
    data = data.copy()
    for variable in data.variables.values():
        # layout read from an earlier file (contiguous storage, its chunks) would clash with
        # deflation; the new file chooses its own
        for key in ("contiguous", "chunksizes", "original_shape", "source"):
            variable.encoding.pop(key, None)
    with atomic_output(path) as temporary:
        data.to_netcdf(temporary, engine="netcdf4", encoding=compressed_encoding(data))
    return path
