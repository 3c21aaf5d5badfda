"""Mutated input files for the fuzz tests: the default scenario's five file kinds (run
scenario, drive scenario, vehicle, track, tyre) copied to a folder, one of them changed.

A mutation replaces one value anywhere in a file by a value of another shape or an extreme
number, deletes or adds a key, or replaces the whole file by bytes that are not a scenario.
"""

from __future__ import annotations

import io
import shutil
from pathlib import Path
from typing import Any

from hypothesis import strategies as st
from ruamel.yaml import YAML

ROOT = Path(__file__).resolve().parents[2]
SCENARIOS = ROOT / "scenarios"

#: The files the default run reaches, relative to ``scenarios/``; the run scenario first.
FILES = {
    "run": "ideal_track.yaml",
    "drive": "vehicles/ideal_track_drive.yaml",
    "vehicle": "vehicles/peugeot_406_hdi_loaded.yaml",
    "track": "tracks/ideal_track.yaml",
    "tyre": "tyres/reference_195_65_R15.yaml",
}

ODD_VALUES = st.one_of(
    st.sampled_from([float("nan"), float("inf"), -float("inf"), 0.0, -0.0, 1e-300, -1e-300,
                     1e300, -1e300, 1e15, 1e7, -1.0, 0, 1, -3, 10**400, True, False, None, "",
                     "nan", "1e12", "km/h", "90 km/h", "LF", "left", "none", "\u00e9\u00df",
                     [], {}, [1, 2], ["LF", "LF"], {"a": 1}, [[]], "0x1F"]),
    st.floats(allow_nan=True, allow_infinity=True),
    st.integers(min_value=-10**6, max_value=10**6),
    st.text(max_size=12),
)

GARBAGE = st.sampled_from([
    b"", b"\x00\x01\x02", b"\xff\xfe\x00garbage", b"name: caf\xe9\n", b"- 1\n- 2\n", b"42\n",
    b"just text\n", b"{unclosed: [\n", b"a: b: c\n", b"\t- bad indent\n", b"key: value\n",
    b"name: x\nname: y\n", "name: \u00e9t\u00e9\n".encode(),
])


def copy_scenarios(folder: Path) -> Path:
    """Copy the five default files into ``folder`` with their layout; the run scenario."""
    for relative in FILES.values():
        target = folder / relative
        target.parent.mkdir(parents=True, exist_ok=True)
        shutil.copyfile(SCENARIOS / relative, target)
    return folder / FILES["run"]


def _leaves(node: Any, path: tuple = ()) -> list[tuple]:
    """Paths to every value of a YAML tree (mappings and lists), containers included."""
    found = [path] if path else []
    if isinstance(node, dict):
        for key, value in node.items():
            found += _leaves(value, (*path, key))
    elif isinstance(node, list):
        for index, value in enumerate(node):
            found += _leaves(value, (*path, index))
    return found


@st.composite
def mutation(draw: st.DrawFn) -> tuple[str, Any]:
    """``(kind, change)``: which file and a function that changes its text."""
    kind = draw(st.sampled_from(sorted(FILES)))
    how = draw(st.sampled_from(["value", "value", "value", "delete", "add", "garbage"]))
    if how == "garbage":
        payload = draw(GARBAGE)
        return kind, ("garbage", payload)
    yaml = YAML(typ="rt")
    data = yaml.load((SCENARIOS / FILES[kind]).read_text(encoding="utf-8"))
    paths = _leaves(data)
    path = draw(st.sampled_from(paths))
    if how == "value":
        return kind, ("value", path, draw(ODD_VALUES))
    if how == "delete":
        return kind, ("delete", path, None)
    return kind, ("add", path[:-1], draw(st.text(min_size=1, max_size=10)))


def apply(run_file: Path, kind: str, change: tuple) -> Path:
    """Write the mutated file among the copies next to ``run_file``; the file changed."""
    target = run_file.parent / FILES[kind]
    if change[0] == "garbage":
        target.write_bytes(change[1])
        return target
    yaml = YAML(typ="rt")
    data = yaml.load(target.read_text(encoding="utf-8"))
    what, path, value = change
    parent = data
    for step in path[:-1] if what != "add" else path:
        parent = parent[step]
    if what == "value":
        parent[path[-1]] = value
    elif what == "delete":
        del parent[path[-1]]
    elif isinstance(parent, dict):
        parent[f"{value}_extra"] = 1.0
    elif isinstance(parent, list):
        parent.append(value)
    stream = io.StringIO()
    yaml.dump(data, stream)
    target.write_text(stream.getvalue(), encoding="utf-8")
    return target
