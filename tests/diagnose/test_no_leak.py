"""A generated recording holds what a logger would and nothing of what was concealed."""

from __future__ import annotations

import warnings

import numpy as np

from diagnose.synthetic import LOGGED, generate
from vehicle.effects import EFFECTS


def test_no_attribute_variable_or_byte_tells_the_truth(car, tmp_path):
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        rec, truth = generate(car, np.random.default_rng(5), "road_grade", noise=0.02)
    ds = rec.dataset
    allowed = set(LOGGED) | {"vy", "time", "wheel"}
    assert set(ds.variables) <= allowed
    words = [n for n in EFFECTS.names() if n != "none"] + ["truth", "concealed", "effect",
                                                           "grade", "factor"]
    texts = [str(v) for v in ds.attrs.values()] + [str(v) for var in ds.variables.values()
                                                   for v in var.attrs.values()]
    for text in texts:
        assert not any(w in text.lower() for w in words), text
    path = rec.to_netcdf(tmp_path / "rec.nc")
    raw = path.read_bytes().lower()
    for word in words:
        assert word.encode() not in raw, word
    value = next(iter(truth.effect.values.values()))
    assert f"{value:.6g}".encode() not in raw
