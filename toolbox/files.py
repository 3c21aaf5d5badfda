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
# the int32 a netCDF reader masks as missing when a variable has no _FillValue (netCDF-C's
# NC_FILL_INT): a packed series never stores it
_INT32_FILL = -2147483647


def compressed_encoding(data: xr.Dataset, level: int = 9) -> dict[str, dict]:
    """netCDF encoding that deflates every numeric variable (zlib with byte shuffle).

    Lossless: values read back bit for bit. A float64 series that is exactly ``offset + k
    step`` (a time coordinate) is stored as the integers ``k`` with ``scale_factor`` and,
    when not zero, ``add_offset`` (:func:`exact_step_packing`), which every CF reader decodes
    to the same bits; any other series is stored as it is. Long text variables (more than
    ``LONG_TEXT`` labels, e.g. the track section at every sample) become deflated character
    arrays, which read back as the same strings (as an object array); short ones are left as
    they are, since netCDF4 cannot deflate variable-length strings. Every variable is one
    chunk: the series are read whole, and one chunk deflates better than several (measured on
    results.nc). Only zlib is used, the one compressor built into every HDF5 library: the
    files open in any netCDF-4 reader without a filter plugin.

    Parameters
    ----------
    data : xarray.Dataset
        The dataset to be written.
    level : int
        zlib's compression level, 1 (fastest) to 9 (smallest).

    Returns
    -------
    dict
        The ``encoding`` argument of :meth:`xarray.Dataset.to_netcdf`, by variable name; it
        replaces whatever encoding the variables carry.
    """
    encoding = {}
    for name, variable in data.variables.items():
        if variable.ndim == 0:
            continue
        deflate = {"zlib": True, "complevel": level, "shuffle": True}
        if variable.dtype.kind in "fiub":
            encoding[name] = {**(exact_step_packing(variable, name) or {}), **deflate}
        elif variable.dtype.kind in "OUS" and variable.size > LONG_TEXT and _all_text(variable):
            encoding[name] = {"dtype": "S1", **deflate}
    return encoding


def exact_step_packing(variable: xr.Variable, name: str) -> dict | None:
    """The int32 packing under which a float64 series reads back to the bit, if there is one.

    A series is packed when it is exactly ``add_offset + k * scale_factor`` with integers ``k``:
    the step is tried as the median difference and rounded to 12 and 6 significant digits, the
    offset as 0 and as the first value. A packing is returned only when decoding it gives
    every value back to the bit, both as netCDF4-python and netCDF-C readers decode
    (``k * scale_factor + add_offset`` in float64) and through the encoder and decoder of
    the installed xarray. A -0.0, NaN, infinities, counts beyond int32 and times that
    accumulate rounding (a running sum of ``dt``) fail that test and keep float64.

    Parameters
    ----------
    variable : xarray.Variable
        A variable of the dataset to be written.
    name : str
        Its name; a series that is not its dimension's coordinate also gets a ``_FillValue``
        (netCDF's default int32 fill, which no packed value takes), as CF asks of packed data
        that is not a coordinate.

    Returns
    -------
    dict or None
        ``dtype``, ``scale_factor`` [the variable's unit], when not zero ``add_offset`` [the
        variable's unit], and ``_FillValue`` for a series that is not a coordinate, for the
        ``encoding`` of :meth:`xarray.Dataset.to_netcdf`; None when the variable is not a
        one-dimensional float64 series of at least 3 finite values with such a step.
    """
    import numpy as np
    import xarray as xr

    values = variable.values
    if variable.ndim != 1 or values.dtype != np.float64 or values.size < 3 \
            or not np.all(np.isfinite(values)):
        return None
    median_step = float(np.median(np.diff(values)))
    if median_step == 0.0 or not np.isfinite(median_step):
        return None
    steps = dict.fromkeys((float(f"{median_step:.12g}"), float(f"{median_step:.6g}"),
                           median_step))
    for step in steps:
        for offset in dict.fromkeys((0.0, float(values[0]))):
            with np.errstate(all="ignore"):
                counts = np.rint((values - offset) / step)
            if not np.all(np.abs(counts) < -_INT32_FILL):  # also excludes the fill value
                continue
            packing = {"dtype": "int32", "scale_factor": step}
            if offset != 0.0:  # (a first value -0.0 is tried as the offset 0.0)
                packing["add_offset"] = offset
            if variable.dims != (name,):
                packing["_FillValue"] = np.int32(_INT32_FILL)
            # netCDF4-python's and netCDF-C's decoding: k * scale_factor (+ add_offset)
            plain = counts.astype(np.int32).astype(np.float64) * step
            if "add_offset" in packing:
                plain = plain + offset
            if not _same_bits(plain, values):
                continue
            # the integers xarray's encoder makes of the values, and its decoding of them
            encoded = xr.conventions.encode_cf_variable(
                xr.Variable(variable.dims, values, encoding=dict(packing)), name=name)
            decoded = xr.conventions.decode_cf_variable(name, encoded)
            if encoded.dtype == np.int32 and _same_bits(np.asarray(decoded.values), values) \
                    and np.array_equal(np.asarray(encoded.values), counts):
                return packing
    return None


def _same_bits(first, second) -> bool:
    """Equal float arrays to the bit (signed zeros told apart)."""
    import numpy as np

    return first.dtype == second.dtype and first.shape == second.shape \
        and bool(np.array_equal(first.view(np.uint64), second.view(np.uint64)))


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
                # a scalar keeps the packing it was read with (its scale_factor needs its
                # dtype); an array's whole encoding comes from compressed_encoding
                continue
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
