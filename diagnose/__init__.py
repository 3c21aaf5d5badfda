"""Diagnose: from the mismatch between simulation and recordings to missing physics.

Recordings (docs/recordings.md): :class:`Recording`, :func:`load_recording`, the channel
registry :data:`CHANNELS`.
"""

from diagnose.adapters import load_csv, load_recording
from diagnose.channels import CHANNELS, MAX_NAN_FRACTION, WHEELS, Channel, all_channels
from diagnose.column_map import parse_column_map
from diagnose.mdf import load_mdf
from diagnose.recording import Recording, RecordingWarning, load_netcdf

__all__ = ["CHANNELS", "MAX_NAN_FRACTION", "WHEELS", "Channel", "Recording", "RecordingWarning",
           "all_channels", "load_csv", "load_mdf", "load_netcdf", "load_recording",
           "parse_column_map"]
