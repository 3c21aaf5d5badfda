"""Reading user input: YAML with line numbers, clear errors, suggestions for near-miss names.

Every input error raised by the project is an :class:`InputError`; the command line turns it into
a message on stderr and exit code 2.
"""

from __future__ import annotations

import difflib
import math
from collections.abc import Iterable, Mapping
from pathlib import Path
from typing import Any

from ruamel.yaml import YAML
from ruamel.yaml.error import YAMLError


class InputError(ValueError):
    """A user input that cannot be used: names the file, the key, its line and what was expected."""

    def __init__(
        self,
        message: str,
        *,
        file: str | Path | None = None,
        key: str | None = None,
        line: int | None = None,
        expected: str | None = None,
        suggestions: Iterable[str] = (),
    ) -> None:
        self.file = str(file) if file is not None else None
        self.key = key
        self.line = line
        self.expected = expected
        self.suggestions = list(suggestions)
        where = ""
        if self.file:
            where = self.file + (f":{line}" if line is not None else "")
        parts = [f"{where}: " if where else ""]
        if key:
            parts.append(f"key '{key}': ")
        parts.append(message)
        if expected:
            parts.append(f" (expected {expected})")
        if self.suggestions:
            parts.append("; did you mean " + " or ".join(f"'{s}'" for s in self.suggestions) + "?")
        super().__init__("".join(parts))


def closest(name: str, candidates: Iterable[str], n: int = 3) -> list[str]:
    """Return up to ``n`` candidates that look like ``name`` (typos, case).

    Parameters
    ----------
    name : str
        The name given.
    candidates : iterable of str
        The valid names.
    n : int
        The most names to return.

    Returns
    -------
    list of str
        The closest candidates, closest first; empty when none is near.
    """
    pool = list(candidates)
    lowered = {c.lower(): c for c in pool}
    hits = difflib.get_close_matches(name.lower(), list(lowered), n=n, cutoff=0.5)
    return [lowered[h] for h in hits]


def load_yaml(path: str | Path) -> Any:
    """Load a YAML file keeping line numbers (ruamel round-trip mappings carry ``.lc``).

    Parameters
    ----------
    path : str or pathlib.Path
        The YAML file, UTF-8 encoded, holding a mapping at the top level.

    Returns
    -------
    ruamel.yaml.comments.CommentedMap
        The file's top-level mapping.

    Raises
    ------
    InputError
        If the file is missing, not UTF-8, not valid YAML, empty or not a mapping.
    """
    path = Path(path)
    if not path.is_file():
        raise InputError("file not found", file=path)
    raw = path.read_bytes()
    try:
        text = raw.decode("utf-8")
    except UnicodeDecodeError as exc:
        line = raw[:exc.start].count(b"\n") + 1
        raise InputError(f"byte 0x{raw[exc.start]:02x} at offset {exc.start} is not UTF-8 text",
                         file=path, line=line, expected="a UTF-8 encoded YAML file") from None
    yaml = YAML(typ="rt")
    try:
        data = yaml.load(text)
    except YAMLError as exc:
        mark = getattr(exc, "problem_mark", None)
        line = mark.line + 1 if mark is not None else None
        raise InputError(f"not valid YAML: {getattr(exc, 'problem', exc)}", file=path,
                         line=line) from exc
    if data is None:
        raise InputError("file is empty", file=path, expected="a YAML mapping")
    if not isinstance(data, Mapping):
        raise InputError(f"the file holds a {_yaml_kind(data)} at the top level", file=path,
                         line=1, expected="a mapping of keys to values (key: value lines)")
    return data


def _yaml_kind(value: Any) -> str:
    if isinstance(value, list):
        return "list"
    if isinstance(value, str):
        return "text"
    return "number" if isinstance(value, int | float) else type(value).__name__


def key_line(mapping: Any, key: str) -> int | None:
    """Line (1-based) of ``key`` in a ruamel mapping, or None when unknown.

    Parameters
    ----------
    mapping : Any
        A mapping read by :func:`load_yaml` (any other object gives None).
    key : str
        The key.
    """
    lc = getattr(mapping, "lc", None)
    if lc is None:
        return None
    try:
        return lc.key(key)[0] + 1
    except (KeyError, TypeError, AttributeError):
        return None


def mapping_line(mapping: Any) -> int | None:
    """Line (1-based) where a ruamel mapping starts, or None.

    Parameters
    ----------
    mapping : Any
        A mapping read by :func:`load_yaml` (any other object gives None).
    """
    lc = getattr(mapping, "lc", None)
    return lc.line + 1 if lc is not None else None


def require_mapping(value: Any, *, file: str | Path | None, key: str, line: int | None) -> Mapping:
    """Return ``value`` if it is a mapping, or raise an :class:`InputError`.

    Parameters
    ----------
    value : Any
        The value read.
    file : str or pathlib.Path or None
        The file the value came from, for the message.
    key : str
        The key the value was read under, for the message.
    line : int or None
        The key's line in the file (1-based), for the message.
    """
    if not isinstance(value, Mapping):
        raise InputError(f"got {type(value).__name__}", file=file, key=key, line=line,
                         expected="a mapping of names to values")
    return value


def check_keys(mapping: Mapping, allowed: Iterable[str], *, file: str | Path | None,
               section: str, required: Iterable[str] = ()) -> None:
    """Unknown keys are errors (with the nearest valid name); missing required keys too.

    Parameters
    ----------
    mapping : Mapping
        The mapping read.
    allowed : iterable of str
        The keys it may hold.
    file : str or pathlib.Path or None
        The file it came from, for the message.
    section : str
        Prefix of its keys in the message (``"tyre."``, or ``""`` at the top level).
    required : iterable of str
        The keys it must hold.

    Raises
    ------
    InputError
        On the first unknown or missing key.
    """
    allowed = list(allowed)
    for key in mapping:
        if key not in allowed:
            raise InputError("unknown key", file=file, key=f"{section}{key}",
                             line=key_line(mapping, key),
                             expected="one of " + ", ".join(sorted(allowed)),
                             suggestions=closest(str(key), allowed))
    for key in required:
        if key not in mapping:
            raise InputError("missing", file=file, key=f"{section}{key}",
                             line=mapping_line(mapping), expected="a value")


def as_float(value: Any, *, file: str | Path | None, key: str, line: int | None) -> float:
    """Convert a YAML scalar to float, or raise naming the key.

    Parameters
    ----------
    value : Any
        The value read; an integer or a float, finite (a boolean is not a number here).
    file : str or pathlib.Path or None
        The file the value came from, for the message.
    key : str
        The key the value was read under, for the message.
    line : int or None
        The key's line in the file (1-based), for the message.

    Returns
    -------
    float
        The value, in the unit it was given in.
    """
    if isinstance(value, bool) or not isinstance(value, int | float):
        raise InputError(f"got {value!r}", file=file, key=key, line=line, expected="a number")
    try:
        number = float(value)
    except OverflowError:
        number = math.inf
    if not math.isfinite(number):
        raise InputError(f"got {value!r}", file=file, key=key, line=line,
                         expected="a finite number")
    return number


def read_text(mapping: Mapping, key: str, default: str, *, file: str | Path | None,
              what: str = "a name") -> str:
    """``mapping[key]`` as non-empty text (a name, a description), or ``default`` if absent.

    Parameters
    ----------
    mapping : Mapping
        The mapping read.
    key : str
        The key of the text.
    default : str
        The text when the key is absent.
    file : str or pathlib.Path or None
        The file the mapping came from, for the message.
    what : str
        What the text is, for the message (``"a name"``).
    """
    if key not in mapping:
        return default
    value = mapping[key]
    if not isinstance(value, str) or not value.strip():
        raise InputError(f"got {value!r}", file=file, key=key, line=key_line(mapping, key),
                         expected=f"{what} as text")
    return value
