"""The integer codes of the friction and wear laws, declared once.

Each registry entry (:mod:`parrt.friction`, :mod:`parrt.wear`) sets its ``code`` to one of
these, the numba kernels (:mod:`parrt.kernels.friction`, :mod:`parrt.kernels.wear`) dispatch on
them and the numpy twins of ``tests/reference/`` do the same. They are plain Python, apart from
the kernels, so that the registries, and with them ``parrt check`` and ``parrt list``, load
without numba. The kernels read the codes as compile-time constants: an edit of this file
flushes their cache like an edit of their own (:func:`parrt.kernels.flush_stale_caches`).
"""

from __future__ import annotations

# friction law codes: the integer each entry of parrt.friction.FRICTION_LAWS passes the kernels
NO_FRICTION, SAVKOOR, HUEMER, COULOMB = 0, 1, 2, 3
#: Every friction law code the kernels handle (and the twin, and the registry, declare).
FRICTION_CODES = (NO_FRICTION, SAVKOOR, HUEMER, COULOMB)

# wear law codes: the integer each entry of parrt.wear.WEAR_LAWS passes the kernels
NO_WEAR, POWER_LAW, POWER_LAW_SLIDING_DISTANCE, ENERGY_RATE, ENERGY_RATE_EVOLUTION, ARCHARD = (
    0, 1, 2, 3, 4, 5)
#: Every wear law code the kernel handles (and the twin, and the registry, declare).
WEAR_CODES = (NO_WEAR, POWER_LAW, POWER_LAW_SLIDING_DISTANCE, ENERGY_RATE, ENERGY_RATE_EVOLUTION,
              ARCHARD)
