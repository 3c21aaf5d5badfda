"""How small a results.nc can be: its values, the file, and other coders (docs/wear.md, Outputs).

    parrt run scenarios/ideal_track.yaml -o out
    python benchmarks/netcdf_size.py out/results.nc

Prints, each with its share of the bytes of the numeric values: the file given; the file
written anew by toolbox.files.write_netcdf (zlib level 9, byte shuffle, exact time steps as
integers; lossless, checked here to the bit); as the writer before wrote it (zlib level 4, no
integers); with one chunk per wheel instead of one per variable; with the codecs this netCDF4
carries as HDF5 filter plugins (zstd, blosc; lossless, but a reader needs the plugin); the
histories as float32 (lossy); and three bounds that are not netCDF files: LZMA over the
byte-shuffled floats, a previous-two-samples predictor with XOR then zlib, and the best of
first-, second- and third-order differences of the floats' bits taken as ordered integers,
coded by LZMA (all variables, and the tyre histories alone), against a third of the values.
Then which variables are stored as integers, and how many non-zero history samples are
float32 to the bit.
"""

from __future__ import annotations

import lzma
import sys
import tempfile
import zlib
from pathlib import Path

import numpy as np
import xarray as xr

from toolbox.files import compressed_encoding, write_netcdf

PACKING = ("dtype", "scale_factor", "add_offset", "_FillValue")


def _shuffled(values: np.ndarray) -> bytes:
    return values.view(np.uint8).reshape(-1, values.dtype.itemsize).T.tobytes()


def _predicted_xor(values: np.ndarray) -> bytes:
    """Bits of each sample XOR those of 2 x[n-1] - x[n-2], along the last axis."""
    rows = values.reshape(-1, values.shape[-1])
    guess = np.zeros_like(rows)
    guess[:, 2:] = 2.0 * rows[:, 1:-1] - rows[:, :-2]
    return _shuffled(np.ascontiguousarray(rows).view(np.uint64)
                     ^ np.ascontiguousarray(guess).view(np.uint64))


def _differences_lzma(values: np.ndarray) -> int:
    """Bytes of the best of 1st to 3rd differences (along the last axis) of the float64 bits
    read as integers that order like the floats, zigzagged, shuffled, LZMA at its strongest."""
    bits = np.ascontiguousarray(values.reshape(-1, values.shape[-1])).view(np.int64)
    ordered = np.where(bits < 0, np.int64(-2 ** 63) - bits, bits)
    best = None
    residual = ordered.copy()
    with np.errstate(over="ignore"):
        for _ in range(3):
            residual[:, 1:] = residual[:, 1:] - residual[:, :-1]
            zigzag = ((residual << 1) ^ (residual >> 63)).view(np.uint64)
            size = len(lzma.compress(_shuffled(zigzag), preset=9 | lzma.PRESET_EXTREME))
            best = size if best is None else min(best, size)
    return best


def _same_bits(path: Path, data: xr.Dataset) -> bool:
    with xr.open_dataset(path) as back:
        back = back.load()
    for name, variable in data.variables.items():
        written, read = variable.values, back[name].values
        if written.dtype.kind == "f":
            if read.dtype != written.dtype or not np.array_equal(
                    read.view(f"u{written.dtype.itemsize}"),
                    written.view(f"u{written.dtype.itemsize}")):
                return False
        elif not np.array_equal(read, written):
            return False
    return True


def main(path: str) -> None:
    with xr.open_dataset(path) as data:
        data = data.load()
    for variable in data.variables.values():
        variable.encoding = {}
    numeric = [v.values for v in data.variables.values() if v.dtype.kind in "fiub"]
    floats = {name: np.ascontiguousarray(v.values, dtype=float)
              for name, v in data.variables.items() if v.dtype.kind == "f" and v.ndim > 0}
    raw = sum(v.nbytes for v in numeric)

    def line(label: str, size: int) -> None:
        print(f"{label:44s} {size:>11,d} B  {size / raw:6.3f}")

    line("values (numeric)", raw)
    line("file given", Path(path).stat().st_size)
    with tempfile.TemporaryDirectory() as folder:
        written = write_netcdf(data, Path(folder) / "written.nc")
        line("written now (write_netcdf), lossless"
             + ("" if _same_bits(written, data) else " NOT BIT-EXACT"), written.stat().st_size)
        deflate = compressed_encoding(data)
        before = Path(folder) / "before.nc"
        data.to_netcdf(before, engine="netcdf4", encoding={
            name: {k: v for k, v in spec.items() if k not in PACKING} | (
                {"complevel": 4} if "complevel" in spec else {})
            for name, spec in deflate.items()})
        line("zlib 4, no integer steps (the writer before)", before.stat().st_size)
        per_wheel = Path(folder) / "per_wheel.nc"
        data.to_netcdf(per_wheel, engine="netcdf4", encoding={
            name: spec | ({"chunksizes": (1, *data[name].shape[1:])}
                          if data[name].dims[:1] == ("wheel",) and data[name].ndim > 1 else {})
            for name, spec in deflate.items()})
        line("one chunk per wheel", per_wheel.stat().st_size)
        for label, codec in (("zstd 19, shuffle (needs plugin)",
                              {"compression": "zstd", "complevel": 19, "shuffle": True}),
                             ("blosc_zstd 9, byte shuffle (needs plugin)",
                              {"compression": "blosc_zstd", "complevel": 9, "blosc_shuffle": 1})):
            # blosc refuses a chunk it cannot shrink: only the large floats take the codec
            encoding = {name: ({**codec, **{k: v for k, v in spec.items() if k in
                                            PACKING}}
                               if name in floats and data[name].size >= 1000 else spec)
                        for name, spec in deflate.items()}
            target = Path(folder) / "codec.nc"
            data.to_netcdf(target, engine="netcdf4", encoding=encoding)
            line(label, target.stat().st_size)
        single = data.copy()
        for name in list(single.data_vars):
            if name.startswith(("tyre_", "hub_", "vehicle_")):
                single[name] = single[name].astype(np.float32)
        lossy = write_netcdf(single, Path(folder) / "float32.nc")
        line("histories float32 (lossy)", lossy.stat().st_size)
    line("LZMA, shuffled floats (bound, not netCDF)",
         sum(len(lzma.compress(_shuffled(v))) for v in floats.values()))
    line("predictor XOR, zlib 6 (bound, not netCDF)",
         sum(len(zlib.compress(_predicted_xor(v), 6)) for v in floats.values()))
    differences = {name: _differences_lzma(v) for name, v in floats.items()}
    line("differences, LZMA (bound, not netCDF)", sum(differences.values()))
    line("  of which the tyre_* histories", sum(size for name, size in differences.items()
                                               if name.startswith("tyre_") and name != "tyre_time"))
    line("a third of the values", raw // 3)
    packed = [name for name, spec in compressed_encoding(data).items() if "scale_factor" in spec]
    print(f"stored as integers times a step: {', '.join(packed) or 'none'}")
    histories = np.concatenate([v.ravel() for name, v in floats.items()
                                if name.startswith(("tyre_", "hub_", "vehicle_"))])
    histories = histories[histories != 0.0]
    exact = histories.astype(np.float32).astype(float).view(np.uint64) == histories.view(np.uint64)
    print(f"non-zero history samples that are float32 to the bit: {int(exact.sum())} of "
          f"{histories.size}")


if __name__ == "__main__":
    main(sys.argv[1] if len(sys.argv) > 1 else "out/results.nc")
