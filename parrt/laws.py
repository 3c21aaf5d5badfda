"""The common shape of a law entry: a code the kernels switch on and its packed parameters."""

from __future__ import annotations

from collections.abc import Mapping

import numpy as np

from toolbox.parameter import Parameter


class Law:
    """Base of friction and wear law entries.

    Subclasses set ``code`` (the integer the numba kernels dispatch on), ``parameters`` (their
    declarations, in the order the kernel reads them) and ``source``; their docstring says in
    one sentence what physics they add.
    """

    code: int = 0
    parameters: tuple[Parameter, ...] = ()
    text_parameters: tuple[str, ...] = ()
    source: str = ""

    @classmethod
    def relation_problems(cls, values: Mapping[str, float]) -> list[tuple[str, str, str]]:
        """``(parameter, message, expected)`` for values that are each within their bounds but
        together make no physical sense; none by default.

        Parameters
        ----------
        values
            The law's parameter values by name [SI].
        """
        return []

    @classmethod
    def pack(cls, values: Mapping[str, float]) -> np.ndarray:
        """Parameter values [SI] as the float64 array the kernels read.

        Parameters
        ----------
        values
            The law's parameter values by name [SI]; every declared parameter is needed.
        """
        packed = np.zeros(max(len(cls.parameters), 1))
        for index, parameter in enumerate(cls.parameters):
            packed[index] = float(values[parameter.name])
        return packed
