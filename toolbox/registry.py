"""One registry per swappable slot of physics (friction law, wear law, footprint, ...).

Each entry is named, carries a one-sentence docstring of the physics it adds and its source, and
declares its own parameters. Every slot has a ``none`` entry that switches the physics off.
"""

from __future__ import annotations

from collections.abc import Callable, Iterator
from typing import Generic, TypeVar

from toolbox.inputs import InputError, closest

T = TypeVar("T")


class Registry(Generic[T]):
    """Named entries of one slot.

    Parameters
    ----------
    slot
        Name of the slot, used in error messages (e.g. ``"friction law"``).
    """

    def __init__(self, slot: str) -> None:
        self.slot = slot
        self._entries: dict[str, T] = {}

    def register(self, name: str) -> Callable[[T], T]:
        """Decorator that adds an entry under ``name``; duplicate names are programming errors.

        Parameters
        ----------
        name : str
            The entry's name, unique in the slot.
        """

        def add(entry: T) -> T:
            if name in self._entries:
                raise RuntimeError(f"{self.slot} '{name}' registered twice")
            doc = getattr(entry, "__doc__", None)
            if not doc or not doc.strip():
                raise RuntimeError(f"{self.slot} '{name}' needs a docstring saying its physics")
            self._entries[name] = entry
            return entry

        return add

    def get(self, name: str, *, file: str | None = None, key: str | None = None,
            line: int | None = None) -> T:
        """Return the entry ``name`` or raise an :class:`InputError` listing the closest names.

        Parameters
        ----------
        name : str
            The entry's name.
        file : str or None
            The file the name was read from, for the message.
        key : str or None
            The key it was read under, for the message.
        line : int or None
            The key's line in the file (1-based), for the message.
        """
        try:
            return self._entries[name]
        except KeyError:
            raise InputError(f"unknown {self.slot} '{name}'", file=file, key=key, line=line,
                             expected="one of " + ", ".join(self.names()),
                             suggestions=closest(str(name), self.names())) from None

    def names(self) -> list[str]:
        """Registered names, ``none`` first."""
        return sorted(self._entries, key=lambda n: (n != "none", n))

    def items(self) -> list[tuple[str, T]]:
        """``(name, entry)`` pairs, ``none`` first."""
        return [(name, self._entries[name]) for name in self.names()]

    def __contains__(self, name: object) -> bool:
        return name in self._entries

    def __iter__(self) -> Iterator[str]:
        return iter(self.names())
