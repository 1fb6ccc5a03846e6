"""`snaphover linearize`: both decoupled models, state names and eigenvalues."""
from __future__ import annotations

import json
import subprocess
import sys

import numpy as np

from snaphover.cli import main


def test_linearize_json_has_both_models_with_consistent_eigenvalues(capsys):
    assert main(["linearize", "--json"]) == 0
    report = json.loads(capsys.readouterr().out)
    assert report["longitudinal"]["states"] == ["u", "q", "theta", "a"]
    assert report["lateral"]["states"] == ["v", "p", "phi", "b"]
    assert 295 < report["trim"]["rotor_speed_rad_s"] < 310
    for name in ("longitudinal", "lateral"):
        model = report[name]
        A = np.array(model["A"])
        assert A.shape == (4, 4) and np.array(model["B"]).shape == (4, 1)
        printed = np.array([complex(re, im) for re, im in model["eigenvalues"]])
        computed = np.linalg.eigvals(A)
        for ev in computed:  # every eigenvalue of A is printed
            assert np.min(np.abs(printed - ev)) < 1e-9 * max(1.0, abs(ev))
        assert model["paper_deviation_over_tolerance"] <= 1.0
        assert any(e.real > 0 and e.imag != 0 for e in printed)  # the unstable oscillation


def test_linearize_text_output_from_the_installed_command():
    out = subprocess.run(
        [sys.executable, "-m", "snaphover.cli", "linearize"], check=True, capture_output=True, text=True
    ).stdout
    assert "x = [u, q, theta, a]" in out and "x = [v, p, phi, b]" in out
    assert out.count("eigenvalues") == 2
    assert "OUTSIDE" not in out
