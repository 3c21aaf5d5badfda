"""How small a results.nc can be: its values, the file, and other coders (docs/wear.md, Outputs).

    parrt run scenarios/ideal_track.yaml -o out
    python benchmarks/netcdf_size.py out/results.nc

Prints the bytes of the numeric values, of the file as written (toolbox.files.write_netcdf), of
zlib at level 9 through the same writer, of LZMA over the byte-shuffled values and of a
previous-two-samples predictor with XOR then zlib (neither readable as netCDF, bounds only),
and of the histories stored as float32 (lossy).
"""

from __future__ import annotations

import lzma
import sys
import tempfile
import zlib
from pathlib import Path

import numpy as np
import xarray as xr

from toolbox.files import compressed_encoding


def _shuffled(values: np.ndarray) -> bytes:
    return values.view(np.uint8).reshape(-1, values.dtype.itemsize).T.tobytes()


def _predicted_xor(values: np.ndarray) -> bytes:
    """Bits of each sample XOR those of 2 x[n-1] - x[n-2], along the last axis."""
    rows = values.reshape(-1, values.shape[-1])
    guess = np.zeros_like(rows)
    guess[:, 2:] = 2.0 * rows[:, 1:-1] - rows[:, :-2]
    return _shuffled(np.ascontiguousarray(rows).view(np.uint64)
                     ^ np.ascontiguousarray(guess).view(np.uint64))


def main(path: str) -> None:
    with xr.open_dataset(path) as data:
        data = data.load()
    for variable in data.variables.values():
        variable.encoding = {}
    numeric = [v.values for v in data.variables.values() if v.dtype.kind in "fiub"]
    floats = [np.ascontiguousarray(v.values, dtype=float) for v in data.variables.values()
              if v.dtype.kind == "f" and v.ndim > 0]
    print(f"values (numeric)           {sum(v.nbytes for v in numeric):>11,d} B")
    print(f"file as written            {Path(path).stat().st_size:>11,d} B")
    with tempfile.TemporaryDirectory() as folder:
        level9 = Path(folder) / "level9.nc"
        data.to_netcdf(level9, engine="netcdf4", encoding=compressed_encoding(data, level=9))
        print(f"zlib level 9, shuffle      {level9.stat().st_size:>11,d} B")
        single = data.copy()
        for name in list(single.data_vars):
            if name.startswith(("tyre_", "hub_", "vehicle_")):
                single[name] = single[name].astype(np.float32)
        lossy = Path(folder) / "float32.nc"
        single.to_netcdf(lossy, engine="netcdf4", encoding=compressed_encoding(single))
        print(f"histories float32 (lossy)  {lossy.stat().st_size:>11,d} B")
    packed = sum(len(lzma.compress(_shuffled(v))) for v in floats)
    print(f"LZMA, shuffled floats      {packed:>11,d} B")
    print(f"predictor XOR, zlib 6      "
          f"{sum(len(zlib.compress(_predicted_xor(v), 6)) for v in floats):>11,d} B")


if __name__ == "__main__":
    main(sys.argv[1] if len(sys.argv) > 1 else "out/results.nc")
