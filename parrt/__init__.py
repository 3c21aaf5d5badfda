"""parrt: a physical rigid-ring tyre with a 2D brush contact, friction and wear laws.

The package is a functional core (plain functions with SI arguments) wired by thin classes:
parameters (:mod:`parrt.parameters`) → model pieces (:mod:`parrt.ring`, :mod:`parrt.footprint`,
:mod:`parrt.grid`, :mod:`parrt.friction`, :mod:`parrt.wear`) → solver (:mod:`parrt.rig`) →
solution datasets (:mod:`parrt.datasets`).
"""

__version__ = "0.1.0"
