"""Writing output files so that nothing is ever half-written."""

from __future__ import annotations

import os
import tempfile
from collections.abc import Iterator
from contextlib import contextmanager
from pathlib import Path
from typing import TYPE_CHECKING

if TYPE_CHECKING:  # imported where needed: the command line starts without xarray
    import xarray as xr


def _alive(pid: int) -> bool:
    try:
        os.kill(pid, 0)
    except ProcessLookupError:
        return False
    except PermissionError:  # another user's process
        return True
    return True


def remove_stale_temporaries(folder: Path, stem: str, suffix: str) -> list[Path]:
    """Remove the temporary files an interrupted writer of ``stem`` left in ``folder``.

    A temporary is ``.{stem}.{pid}-XXXX{suffix}``; it is stale when process ``pid`` is gone
    (a ``kill -9`` or a power cut during the write phase). Returns what was removed.
    """
    removed = []
    for candidate in folder.glob(f".{stem}.*-*{suffix}"):
        middle = candidate.name[len(stem) + 2:].split("-", 1)[0]
        if middle.isdigit() and not _alive(int(middle)):
            try:
                candidate.unlink()
                removed.append(candidate)
            except FileNotFoundError:
                pass
    return removed


@contextmanager
def atomic_output(path: str | Path) -> Iterator[Path]:
    """Yield a temporary path beside ``path``; on success rename it to ``path``.

    The temporary file gets the permissions of a normally created one (umask honoured); on an
    error it is removed and ``path`` is left as it was.
    """
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    suffix = path.suffix or ".tmp"
    remove_stale_temporaries(path.parent, path.stem, suffix)
    # the writer's process id in the name tells a later run whether the writer still lives
    handle, temporary = tempfile.mkstemp(dir=path.parent, prefix=f".{path.stem}.{os.getpid()}-",
                                         suffix=suffix)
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


def check_output_directory(path: str | Path, *, option: str = "--output") -> Path:
    """Make sure ``path`` is a directory this process can write, or can create, before any
    work; nothing is created (a run that fails on its input leaves no folder behind).

    Raises
    ------
    InputError
        Naming the option, when ``path`` is an existing file, lies under a file, or neither it
        nor the folder it would be created in can be written.
    """
    from toolbox.inputs import InputError

    path = Path(path)
    expected = "a directory that exists or can be created, and can be written"
    existing = next(p for p in (path.absolute(), *path.absolute().parents) if p.exists())
    if not existing.is_dir():
        where = "is a file" if existing == path.absolute() else f"lies under the file {existing}"
        raise InputError(f"{path} {where}", key=option, expected=expected)
    # try it: create what is missing and a file in it, then take both away again (root, and
    # special file systems, make a permission test alone unreliable)
    missing = [p for p in (path.absolute(), *path.absolute().parents) if not p.exists()]
    created: list[Path] = []
    try:
        for folder in reversed(missing):
            folder.mkdir()
            created.append(folder)
        handle, probe = tempfile.mkstemp(dir=path, prefix=".parrt-write-check.")
        os.close(handle)
        os.remove(probe)
    except OSError as exc:
        raise InputError(f"{path} cannot be written ({exc.strerror or exc})", key=option,
                         expected=expected) from None
    finally:
        for folder in reversed(created):
            folder.rmdir()
    return path
