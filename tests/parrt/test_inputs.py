"""Bad input fails clearly: file, key, line, what was expected, nearest valid name; exit 2."""

from __future__ import annotations

from pathlib import Path

import pytest

from parrt.inputs import InputError
from parrt.parameters import load_tyre
from parrt.rig import RigCondition
from scenarios.cli import main

from .conftest import REFERENCE_TYRE


def edited(tmp_path: Path, old: str, new: str) -> Path:
    text = REFERENCE_TYRE.read_text()
    assert old in text
    path = tmp_path / "tyre.yaml"
    path.write_text(text.replace(old, new, 1))
    return path


def line_of(path: Path, fragment: str) -> int:
    return next(n for n, line in enumerate(path.read_text().splitlines(), 1) if fragment in line)


def test_unknown_key_names_file_key_line_and_nearest_name(tmp_path):
    path = edited(tmp_path, "  K_sy:", "  K_syy:")
    with pytest.raises(InputError) as error:
        load_tyre(path)
    message = str(error.value)
    assert str(path) in message
    assert f":{line_of(path, 'K_syy')}:" in message
    assert "structure.K_syy" in message
    assert error.value.suggestions[0] == "K_sy"


def test_negative_stiffness_names_parameter_and_bounds(tmp_path):
    path = edited(tmp_path, "  K_sx: 1.2e6", "  K_sx: -5.0")
    with pytest.raises(InputError) as error:
        load_tyre(path)
    assert "K_sx = -5" in str(error.value)
    assert "1000 <= K_sx <= 1e+08" in str(error.value)
    assert error.value.line == line_of(path, "K_sx: -5.0")


def test_negative_friction_coefficient_is_refused(tmp_path):
    path = edited(tmp_path, "  mu_0: 0.90", "  mu_0: -0.1")
    with pytest.raises(InputError, match=r"mu_0 = -0.1 is outside its bounds"):
        load_tyre(path)


def test_unknown_law_lists_the_known_ones(tmp_path):
    path = edited(tmp_path, "model: savkoor", "model: savkor")
    with pytest.raises(InputError) as error:
        load_tyre(path)
    assert "coulomb" in str(error.value) and "huemer" in str(error.value)
    assert error.value.suggestions == ["savkoor"]


def test_missing_parameter_is_an_error_not_a_default(tmp_path):
    path = edited(tmp_path, "  tan_delta: 0.20", "")
    with pytest.raises(InputError, match="compound.tan_delta"):
        load_tyre(path)


def test_changing_an_unknown_parameter_raises(reference_tyre):
    with pytest.raises(InputError) as error:
        reference_tyre.replace(E_prim=1e6)
    assert error.value.suggestions[0] == "E_prime"


@pytest.mark.parametrize("fz", [0.0, -100.0])
def test_rig_refuses_non_positive_load(fz):
    with pytest.raises(InputError, match="Fz > 0"):
        RigCondition(20.0, 0.0, 0.0, 0.0, fz)


def test_command_exits_2_and_writes_nothing(tmp_path, capsys):
    path = edited(tmp_path, "  K_sy:", "  K_syy:")
    out = tmp_path / "out"
    assert main(["testrig", str(path), "-o", str(out)]) == 2
    assert "did you mean 'K_sy'" in capsys.readouterr().err
    assert not out.exists()


def test_command_refuses_non_positive_rig_load(tmp_path, capsys):
    out = tmp_path / "out"
    assert main(["testrig", str(REFERENCE_TYRE), "-o", str(out), "--loads", "4500,0"]) == 2
    assert "Fz > 0 N" in capsys.readouterr().err
    assert not out.exists()
