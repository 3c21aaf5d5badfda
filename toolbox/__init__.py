"""The project's generic toolbox: nothing in it knows of tyres, cars or tracks.

* :mod:`toolbox.inputs`: reading user input (YAML with line numbers,
  :class:`~toolbox.inputs.InputError`, suggestions for near-miss names);
* :mod:`toolbox.parameter`: the declaration of one physical parameter (unit, bounds, source);
* :mod:`toolbox.registry`: named registries of swappable entries;
* :mod:`toolbox.files`: writing output files so that nothing is ever half-written.

Every other first-party package may import it; it imports none of them.
"""
