"""Diagnose: from the mismatch between simulation and recordings to missing physics.

Recordings (docs/recordings.md): :class:`Recording`, :func:`load_recording`, the channel
registry :data:`CHANNELS`. The names are imported on first use, so that a light submodule
(the wear hypotheses' registry, which ``parrt list`` shows) does not bring in pandas and xarray.
"""

from importlib import import_module

_HOMES = {"load_csv": "adapters", "load_recording": "adapters", "CHANNELS": "channels",
          "MAX_NAN_FRACTION": "channels", "WHEELS": "channels", "Channel": "channels",
          "all_channels": "channels", "parse_column_map": "column_map", "load_mdf": "mdf",
          "Recording": "recording", "RecordingWarning": "recording", "load_netcdf": "recording"}

__all__ = sorted(_HOMES)


def __getattr__(name: str):
    if name in _HOMES:
        value = getattr(import_module(f"diagnose.{_HOMES[name]}"), name)
        globals()[name] = value
        return value
    raise AttributeError(f"module 'diagnose' has no attribute {name!r}")
