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
    (a ``kill -9`` or a power cut during the write phase).

    Parameters
    ----------
    folder : pathlib.Path
        The folder of the output.
    stem : str
        The output's name without its suffix.
    suffix : str
        The output's suffix, with its dot (``".nc"``).

    Returns
    -------
    list of pathlib.Path
        The temporaries removed.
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

    Parameters
    ----------
    path : str or pathlib.Path
        The output file; its folder is created if missing.

    Yields
    ------
    pathlib.Path
        The temporary file to write.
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


# text variables longer than this (a label per time sample) are stored as deflated character
# arrays; shorter ones (wheel and section names) stay variable-length strings, as readers expect
LONG_TEXT = 64


def compressed_encoding(data: xr.Dataset, level: int = 4) -> dict[str, dict]:
    """netCDF encoding that deflates every numeric variable (zlib with byte shuffle).

    Lossless: values read back bit for bit. Long text variables (more than ``LONG_TEXT``
    labels, e.g. the track section at every sample) become deflated character arrays, which
    read back as the same strings (as an object array); short ones are left as they are, since
    netCDF4 cannot deflate variable-length strings. Every variable is one chunk: the series
    are read whole, and one chunk deflates better than several (measured on results.nc).

    Parameters
    ----------
    data : xarray.Dataset
        The dataset to be written.
    level : int
        zlib's compression level, 1 (fastest) to 9 (smallest).

    Returns
    -------
    dict
        The ``encoding`` argument of :meth:`xarray.Dataset.to_netcdf`, by variable name.
    """
    encoding = {}
    for name, variable in data.variables.items():
        if variable.ndim == 0:
            continue
        if variable.dtype.kind in "fiub":
            encoding[name] = {"zlib": True, "complevel": level, "shuffle": True}
        elif variable.dtype.kind in "OUS" and variable.size > LONG_TEXT and _all_text(variable):
            encoding[name] = {"dtype": "S1", "zlib": True, "complevel": level, "shuffle": True}
    return encoding


def _all_text(variable: xr.Variable) -> bool:
    """Whether every element is a string (an object array may hold anything)."""
    if variable.dtype.kind in "US":
        return True
    return all(isinstance(item, str) for item in variable.values.ravel())


def netcdf_to(data: xr.Dataset, path: str | Path) -> Path:
    """Write ``data`` to ``path`` with :func:`compressed_encoding`, whatever layout its
    variables were read with (not atomic: :func:`write_netcdf` is).

    Parameters
    ----------
    data : xarray.Dataset
        The dataset; it is copied, not changed.
    path : str or pathlib.Path
        The netCDF file to write (replaced if it exists).

    Returns
    -------
    pathlib.Path
        ``path``.
    """
    data = data.copy()
    for variable in data.variables.values():
        # layout read from an earlier file (contiguous storage, its chunks, its compression)
        # would clash with deflation; the new file chooses its own
        for key in ("contiguous", "chunksizes", "original_shape", "source", "zlib",
                    "complevel", "shuffle", "compression", "fletcher32", "dtype"):
            if key == "dtype" and variable.dtype.kind not in "OUS":
                continue  # a packed or narrowed numeric dtype is the data's own choice
            variable.encoding.pop(key, None)
    data.to_netcdf(path, engine="netcdf4", encoding=compressed_encoding(data))
    return Path(path)


def write_netcdf(data: xr.Dataset, path: str | Path) -> Path:
    """Write ``data`` to ``path`` compressed and atomically (temporary name, then rename).

    Parameters
    ----------
    data : xarray.Dataset
        The dataset; it is copied, not changed.
    path : str or pathlib.Path
        The netCDF file; it appears whole or not at all.

    Returns
    -------
    pathlib.Path
        ``path``.
    """
    path = Path(path)
    with atomic_output(path) as temporary:
        netcdf_to(data, temporary)
    return path


def check_output_directory(path: str | Path, *, option: str = "--output") -> Path:
    """Make sure ``path`` is a directory this process can write, or can create, before any
    work; nothing is created (a run that fails on its input leaves no folder behind).

    Parameters
    ----------
    path : str or pathlib.Path
        The output directory.
    option : str
        The command-line option that named it, for the message.

    Returns
    -------
    pathlib.Path
        ``path``.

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
