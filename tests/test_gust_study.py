"""The gust study's package side: the conditions="paper" preset, its data and the summary's
treatment of missing runs. The study's findings are checked by notebook 10."""
from __future__ import annotations

import json
import math
from importlib import resources

import numpy as np
import pytest

import snaphover as sh
from snaphover import gust_study
from snaphover.settings import CONDITIONS, conditions_settings


def preset():
    return json.loads(resources.files("snaphover").joinpath("data", "paper_conditions.json").read_text())


def test_paper_conditions_apply_the_study_variant_and_its_retuned_gains():
    settings = preset()["settings"]
    variant = gust_study.variants()[gust_study.PAPER_CONDITIONS]
    # The preset is the study's variant plus the tuner's gains for it, reproduced here by
    # running the tuner again (deterministic Nelder-Mead): the data has one source.
    assert settings == {**variant, **gust_study.retuned_gains(variant)}
    s = sh.scenarios.get("snapshot-2d", overrides={"conditions": "paper"})
    c = s.config
    assert c.wind.convection.name == "airspeed" and not c.wind.vertical_gusts
    assert not c.helicopter.delay_rotor_and_tail
    assert c.controller.height.kp == settings["controller.height.kp"]
    assert c.controller.yaw.kd == settings["controller.yaw.kd"]


def test_spec_conditions_change_nothing_and_bad_names_are_refused():
    assert CONDITIONS == ("baseline", "paper")
    assert conditions_settings("baseline") == {}
    with pytest.warns(DeprecationWarning, match="baseline"):  # the former name, for one release
        assert conditions_settings("spec") == {}
    default = sh.scenarios.get("snapshot-2d").settings()
    assert sh.scenarios.get("snapshot-2d", overrides={"conditions": "baseline"}).settings() == default
    with pytest.raises(ValueError, match="conditions must be one of"):
        sh.scenarios.get("snapshot-2d", overrides={"conditions": "mars"})


def test_later_settings_override_the_conditions():
    s = sh.scenarios.get("snapshot-2d", overrides={"conditions": "paper", "wind.vertical_gusts": True})
    assert s.config.wind.vertical_gusts


def test_cli_takes_conditions(tmp_path):
    from snaphover import cli

    code = cli.main(["run", "snapshot-2d", "--set", "conditions=paper", "--set", "duration=1",
                     "--out", str(tmp_path / "run"), "--no-figures"])
    assert code == 0
    summary = json.loads((tmp_path / "run" / "summary.json").read_text())
    assert summary["status"] == "ok"


def test_summary_reports_missing_and_stopped_runs_as_missing():
    import pandas as pd

    rows = []
    for seed, (h, done) in enumerate([(0.1, True), (0.2, True), (0.3, True)]):
        rows.append({"factor": "f", "variant": "all done", "feedback": "vision", "seed": seed, "completed": done,
                     **{m: h for m in gust_study.METRICS}})
        rows.append({"factor": "f", "variant": "one stopped", "feedback": "vision", "seed": seed,
                     "completed": seed != 1, **{m: h for m in gust_study.METRICS}})
        rows.append({"factor": "f", "variant": "one missing", "feedback": "vision", "seed": seed, "completed": True,
                     **{m: (math.nan if seed == 2 else h) for m in gust_study.METRICS}})
    s = gust_study.summarise(pd.DataFrame(rows)).set_index("variant")
    assert s.loc["all done", "height_range.median"] == pytest.approx(0.2)
    assert s.loc["all done", "height_range.worst"] == pytest.approx(0.3)
    assert np.isnan(s.loc["one stopped", "height_range.median"]) and s.loc["one stopped", "completed"] == 2
    assert np.isnan(s.loc["one missing", "height_range.worst"])


def test_study_table_ships_every_variant_and_seed():
    table = gust_study.study_table()
    names = {"baseline, shipped gains", *gust_study.variants()}
    assert set(table["variant"]) == names
    counts = table.groupby(["variant", "feedback"]).size()
    assert (counts == 10).all() and len(counts) == 2 * len(names)


def test_study_script_writes_its_table_figure_and_page(tmp_path):
    # scripts/paper_gusts.py end to end on a tiny configuration (1 seed, 1 s runs, the single
    # factors): the table has every variant and feedback, the page every row and the answer.
    import pathlib
    import sys

    import pandas as pd

    scripts = pathlib.Path(__file__).resolve().parent.parent / "scripts"
    sys.path.insert(0, str(scripts))
    import paper_gusts

    (tmp_path / "answer.md").write_text("the answer")
    code = paper_gusts.main(["--seeds", "0:1", "--duration", "1", "--single-only", "--quiet", "--workers", "2",
                             "--work", str(tmp_path / "work"), "--table", str(tmp_path / "t.parquet"),
                             "--figure", str(tmp_path / "f.png"), "--page", str(tmp_path / "p.md"),
                             "--answer", str(tmp_path / "answer.md"),
                             "--conditions", str(tmp_path / "conditions.json")])
    assert code == 0
    table = pd.read_parquet(tmp_path / "t.parquet")
    assert len(table) == 2 * (1 + len(gust_study.SINGLE))
    assert set(table["feedback"]) == {"vision", "truth"}
    page = (tmp_path / "p.md").read_text()
    assert page.count("\n| ") == 1 + 2 * (1 + len(gust_study.SINGLE)) and "the answer" in page
    assert (tmp_path / "f.png").stat().st_size > 10_000
    assert not (tmp_path / "conditions.json").exists()  # written by a full study only
