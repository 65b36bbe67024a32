"""The report's sweep sections: the headline metrics against the swept parameter, the
difference table as collect wrote it, the ice-coverage warnings, the field-size note, and no
ice plots for open water. Rendered from synthetic runs of the quick study's sweeps with three
realizations (ids `<id>-r<k>`, as `realizations: 3` expands them)."""

from __future__ import annotations

import html
import re
from pathlib import Path

import numpy as np
import pytest
import xarray as xr
import yaml

import solver.report.figures as figures_module
import solver.report.report as report_module
from solver.config import study_from_config
from solver.config.study import Study
from solver.io import write_netcdf
from solver.post import collect, matching_open_water, write_metrics
from solver.report import render_report

from helpers import synthetic_runs as syn
from helpers.commands import ROOT

PUBLISHED = ROOT / "data" / "reference" / "published.yaml"
N_REAL = 3
BIG_FIELD = 9000   # floes in the rudder sweep's field: more than the study's about 7 540


def sweep_study(root: Path) -> tuple[Path, dict]:
    """summary.nc and the case files of the quick study's V2 and its rudder (3 realizations,
    one field per realization shared by both angles) and shape (3 realizations, a field per
    shape) sweeps; diameters and speeds vary with the realization by a few %."""
    config = yaml.safe_load((ROOT / "configs" / "quick.yaml").read_text())
    config["cases"] = {"V2": config["cases"]["V2"]}
    config["sweeps"] = {k: config["sweeps"][k] for k in ("shape", "rudder")}
    single = study_from_config(config)
    cases, groups = {}, {}
    for name, ids in single.groups.items():
        for cid in ids:
            for k in range(1 if name == "cases" else N_REAL):
                rid = cid if name == "cases" else f"{cid}-r{k}"
                cases[rid] = {**single.cases[cid], "id": rid, "realization": k}
                groups.setdefault(name, []).append(rid)
    files = {}
    for j, (cid, case) in enumerate(cases.items()):
        d = root / "results" / "quick" / cid
        ice, k, angle = case["ice"], case["realization"], case["manoeuvre"]["rudder_angle_deg"]
        if ice is not None:
            floes = syn.ice_field(shape=ice["shape"], size_m=syn.floe_size_m(ice), concentration=0.1,
                                  x_range=(-6.0, 30.0), y_range=(-30.0, 6.0), seed=k, case_id=cid)
            floes.attrs["n_floes"] = BIG_FIELD if cid.startswith("rudder") else floes.sizes["floe"]
            floes.attrs["region_area_m2"] = 1296.0
            write_netcdf(floes, d / "ice.nc")
        wobble = 1 + 0.02 * (k - 1) * (ice is not None)
        run = syn.circle_turn(cid, diameter_m=37.239 * (35.0 / angle) ** 0.8 * 1.1 * wobble,
                              speed_m_s=0.841 * (0.8 if ice else 1.0) / wobble, execute_s=3.0, dt=0.1,
                              rudder_deg=float(angle), ice=ice, ice_mean_N=20.0 if ice else 0.0,
                              noise_N=4.0 if ice else 0.0, realization=k, seed=j,
                              reference_case=case.get("reference_case", ""))
        write_netcdf(run, d / "run.nc")
        files[cid] = {"run": d / "run.nc", "ice": d / "ice.nc" if ice is not None else None,
                      "metrics": d / "metrics.nc"}
    for cid in cases:
        ow = matching_open_water(cid, cases)
        write_metrics(files[cid]["run"], files[ow]["run"] if ow else None, files[cid]["metrics"])
    study = Study(name="quick", realizations=N_REAL, cases=cases, groups=groups, config=single.config)
    summary = root / "results" / "quick" / "summary.nc"
    collect({c: f["metrics"] for c, f in files.items()}, cases, ["ice.shape", "manoeuvre.rudder_angle_deg"],
            summary, summary.with_suffix(".csv"), study=study)
    # a case whose hull left the ice, as collect flags it once metrics.nc has the share
    ds = xr.load_dataset(summary)
    i = list(ds.case.values).index("shape-triangle")
    ds["ice_coverage_share_min"].values[i] = 0.934
    ds["ice_coverage_below_full"].values[i] = 1
    write_netcdf(ds, summary)
    return summary, files


@pytest.fixture(scope="module")
def rendered(tmp_path_factory):
    root = tmp_path_factory.mktemp("sweep-report")
    summary, files = sweep_study(root)
    published = yaml.safe_load(PUBLISHED.read_text())
    published["comparisons"].append({"reference_case": "R-35", "quantity": "tactical diameter (test value)",
                                     "metric": "tactical_diameter_m", "unit": "m",
                                     "values": [{"label": "test value", "value": 33.3, "primary": True}]})
    pub = root / "published.yaml"
    pub.write_text(yaml.safe_dump(published))
    panels = []
    real = figures_module.sweep_panels

    def spy(p, *a, **kw):
        panels.append(p)
        return real(p, *a, **kw)

    mp = pytest.MonkeyPatch()
    mp.setattr(figures_module, "sweep_panels", spy)
    try:
        out = render_report(summary, files, root / "reports" / "quick.html", pub)
    finally:
        mp.undo()
    return out, out.read_text(encoding="utf-8"), xr.load_dataset(summary), panels


def _section(text: str, anchor: str) -> str:
    return html.unescape(re.search(rf'<section id="{anchor}">(.*?)</section>', text, re.S).group(1))


@pytest.mark.slow
def test_each_sweep_has_its_figure_of_the_headline_metrics(rendered):
    _, text, s, panels = rendered
    for name, dotted in (("shape", "ice.shape"), ("rudder", "manoeuvre.rudder_angle_deg")):
        section = _section(text, f"group-{name}")
        assert f'alt="headline metrics against {dotted}' in section
        assert f'id="group-{name}-answer"' in section and f'href="#group-{name}-answer"' in text
    metrics = [str(m) for m, sw in zip(s.metric.values, s.sweep.values) if sw == "rudder"]
    rudder = panels[[p[0]["xlabel"] for p in panels].index("manoeuvre.rudder_angle_deg (deg)")]
    summary = report_module.Summary(s)
    assert [p["title"] for p in rudder] == [report_module._title(summary, m) for m in metrics]
    td = rudder[metrics.index("tactical_diameter_m")]
    assert td["ticks"] is None and td["ylabel"] == "tactical diameter (m)"
    (series,) = td["series"]
    i15 = list(s.case.values).index("rudder-15deg")
    x, values = series["points"][0]
    assert x == 15.0 and np.array_equal(values, s.tactical_diameter_m.values[i15])   # every realization
    mean, low, high = series["means"][0][1:]
    assert mean == float(s.tactical_diameter_m_ensemble_mean[i15])
    assert low == float(s.tactical_diameter_m_ci95_low[i15])
    assert high == float(s.tactical_diameter_m_ci95_high[i15])
    assert td["published"] == [(35.0, 33.3, "test value")]       # drawn only where it exists
    assert all(not p["published"] for p in rudder if p is not td)
    shape = panels[[p[0]["xlabel"] for p in panels].index("ice.shape")][0]
    assert shape["ticks"] == [(0.0, "circle"), (1.0, "square"), (2.0, "triangle")]


@pytest.mark.slow
def test_the_difference_table_shows_what_collect_wrote(rendered):
    _, text, s, _ = rendered
    section = _section(text, "group-rudder")
    table = re.search(r'<table class="differences">(.*?)</table>', section, re.S).group(1)
    rows = re.findall(r"<tr>(.*?)</tr>", table.split("<tbody>")[1], re.S)
    keep = [k for k, sw in enumerate(s.sweep.values) if sw == "rudder"]
    assert len(rows) == len(keep) > 0
    # the tactical diameter is defined for every realization of both angles: a 3-pair interval
    assert int(s.difference_n.values[keep[0]]) == N_REAL and s.metric.values[keep[0]] == "tactical_diameter_m"
    for row, k in zip(rows, keep):
        cells = [re.sub(r"<[^>]+>", "", c).strip() for c in re.findall(r"<td[^>]*>(.*?)</td>", row, re.S)]
        unit = str(s.metric_units.values[k])
        fmt = report_module.fmt
        assert cells[1] == f"{s.from_value.values[k]} → {s.to_value.values[k]}"
        assert cells[4] == fmt(s.difference_mean.values[k], unit)
        n = int(s.difference_n.values[k])
        low, high = (fmt(s[f"difference_ci95_{e}"].values[k], unit) for e in ("low", "high"))
        undefined = "— (no values)" if n == 0 else "undefined (n = 1)"
        assert cells[5] == (f"{low} to {high}" if n >= 2 else undefined)
        assert cells[6] == "paired"                           # one field per realization for both angles
        assert cells[7] == ("yes" if int(s.difference_resolved.values[k]) else "no")
        assert cells[8] == fmt(s.difference_min_resolvable.values[k], unit)
        assert cells[10] == str(n)
    shape = _section(text, "group-shape")
    assert "unpaired (Welch)" in shape and "paired</td>" not in shape


@pytest.mark.slow
def test_coverage_warnings_and_the_enlarged_field(rendered):
    _, text, _, _ = rendered
    warn = "shape-triangle: the hull (with its margin) was inside the ice for 93.4 %"
    assert warn in _section(text, "overview") and warn in _section(text, "group-shape")
    assert "⚠ 93.4 %" in _section(text, "overview")
    assert warn not in _section(text, "group-rudder")
    rudder = _section(text, "group-rudder")
    for label in ("rudder-15deg", "rudder-35deg"):
        assert (f"{label}: its field holds 9,000 floes over 1,296 m², more than the reference study's "
                "about 7 540 floes: the field was enlarged to hold the whole manoeuvre with 2 beams"
                ) in rudder
    assert "enlarged" not in _section(text, "group-shape")    # the study gives no count for S


def test_open_water_histories_have_no_ice_panels():
    import io

    from PIL import Image

    ow = {"V2": [syn.circle_turn("V2", dt=0.5, turn_deg=90)]}
    iced = {"R": [syn.circle_turn("R", dt=0.5, turn_deg=90, ice={"shape": "square"}, ice_mean_N=5.0)]}
    height = {key: Image.open(io.BytesIO(figures_module.histories(runs, frozenset(o)))).size[1]
              for key, (runs, o) in {"ow": (ow, {"V2"}), "both": ({**ow, **iced}, {"V2"})}.items()}
    # 10 panels in 5 rows with ice, 7 in 4 rows without (2.3 in a row at 100 dpi)
    assert height == {"ow": 920, "both": 1150}
