"""The brush tyres' contact modes (a run scenario's ``contact``): how often the brush tyre's
contact is updated, a numerical choice whose reference is the transient update."""

from __future__ import annotations

from collections.abc import Callable

from toolbox.registry import Registry


class _Contact:
    """A contact mode of the brush tyres (the scenario's ``contact``): the function that runs a
    wheel on a hub history (``module:function``, imported in the worker that runs it) and
    whether coupled mode holds steady steps (:mod:`parrt.quasi_steady_loop`)."""

    def __init__(self, simulate: str, held: bool, doc: str) -> None:
        self.simulate = simulate
        self.held = held
        self.__doc__ = doc

    def function(self) -> Callable:
        """The simulation-mode function, ``(model, history, chunk=...) -> (Dataset, state)``."""
        import importlib

        module, name = self.simulate.split(":")
        return getattr(importlib.import_module(module), name)


CONTACT: Registry[_Contact] = Registry("contact mode")
CONTACT.register("transient")(_Contact(
    "parrt.simulate:simulate_history", False,
    "Every brush step of the lap, the reference: the transient update of the whole patch "
    "(parrt.simulate; in coupled mode at every vehicle step)."))
CONTACT.register("quasi_steady")(_Contact(
    "parrt.quasi_steady:simulate_history_quasi_steady", True,
    "Where the hub inputs hold still for many patch transits, the steady field is carried "
    "instead of updated (parrt.quasi_steady; in coupled mode held steps, "
    "parrt.quasi_steady_loop), within 2 % of the transient update (docs/tyre.md, "
    "docs/vehicle.md)."))
