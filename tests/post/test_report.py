"""The HTML report, rendered from synthetic runs of the quick study's cases (through the real
metrics and collect functions): self-contained (no external URL; every image a data: PNG)
and loading cleanly in headless Chromium (no console message, every image decoded)."""

from __future__ import annotations

import base64
import os
import re
import shutil
import subprocess
import sys
from html.parser import HTMLParser

import numpy as np
import pytest
import yaml

import solver.report.report as report_module
from solver.report import render_report

from helpers import synthetic_runs as syn
from helpers.commands import ROOT

PNG_MAGIC = b"\x89PNG\r\n\x1a\n"
PUBLISHED = ROOT / "data" / "reference" / "published.yaml"


@pytest.fixture(scope="module")
def report(tmp_path_factory):
    """(html path, html text, case files, study config) of the quick study's report."""
    root = tmp_path_factory.mktemp("report")
    config = yaml.safe_load((ROOT / "configs" / "quick.yaml").read_text())
    summary, files, _, _ = syn.write_study(root, config, dt=0.1)
    out = render_report(summary, files, root / "reports" / "quick.html", PUBLISHED)
    return out, out.read_text(encoding="utf-8"), files, config


class _Refs(HTMLParser):
    """Every URL-bearing attribute, every <img>, and every id."""

    def __init__(self):
        super().__init__()
        self.refs, self.imgs, self.ids = [], [], set()

    def handle_starttag(self, tag, attrs):
        attrs = dict(attrs)
        if "id" in attrs:
            self.ids.add(attrs["id"])
        for key in ("src", "href", "srcset", "poster", "data", "action", "formaction", "background"):
            if key in attrs:
                self.refs.append((tag, key, attrs[key]))
        if tag == "img":
            self.imgs.append(attrs.get("src", ""))
        if tag == "link" or (tag == "script" and "src" in attrs):
            self.refs.append((tag, "external-resource", attrs.get("href") or attrs.get("src")))


@pytest.mark.slow
def test_report_is_self_contained(report):
    path, text, _, _ = report
    parser = _Refs()
    parser.feed(text)
    assert not re.search(r"(https?|ftp|file):", text, re.I), "an absolute URL in the report"
    assert "@import" not in text and not re.search(r"url\((?!\s*['\"]?data:)", text)
    for tag, key, value in parser.refs:
        assert key != "external-resource", (tag, value)
        if value.startswith("data:"):
            assert tag == "img" and value.startswith("data:image/png;base64,"), (tag, key)
        elif value.startswith("#"):
            assert value[1:] in parser.ids, f"dangling anchor {value}"
        else:
            # only relative links to the case and summary NetCDF files, which exist
            assert not re.match(r"^[a-z][a-z0-9+.-]*:|^//|^/", value, re.I), value
            assert value.endswith(".nc"), value
            assert (path.parent / value).resolve().is_file(), value
    assert len(parser.imgs) >= 9   # 4 sections x (trajectories + histories) + shape/modulus panels
    for src in parser.imgs:
        assert src.startswith("data:image/png;base64,")
        data = base64.b64decode(src.split(",", 1)[1], validate=True)
        assert data.startswith(PNG_MAGIC) and len(data) > 5000


@pytest.mark.slow
def test_report_has_every_section_and_the_published_comparison(report):
    _, text, files, config = report
    for anchor in ("overview", "validation", "group-cases", "group-shape", "group-modulus",
                   "group-rudder", "model-limits", "provenance", "files"):
        assert f'id="{anchor}"' in text, anchor
        assert f'href="#{anchor}"' in text, anchor   # in the table of contents
    for published in ("42.414", "42.836", "49.147", "37.239", "0.841", "65.191", "1.761"):
        assert published in text, published
    assert "HSVA model test" in text and "DRAFT TEXT" in text
    assert "unbreakable" in text                           # the model-limits draft is in
    assert "S and R cases use V1" in text                  # STUDY.md: say so in every report
    for cid in files:
        assert f">{cid}<" in text, cid
    # links: ice.nc (not for open water), run.nc and metrics.nc of every case, and summary.nc
    n_ice = sum(1 for f in files.values() if f["ice"] is not None)
    links = re.findall(r'href="([^"#][^"]*)"', text)
    assert len(links) == n_ice + 2 * len(files) + 1
    assert sum(link.endswith("summary.nc") for link in links) == 1


def test_report_number_formatting():
    r = report_module
    assert r.fmt(float("nan"), "m") == "—"
    assert r.fmt(1.2627e6, "N") == "1.263 MN"
    assert r.fmt(37.2389, "m", 2) == "37.24"
    assert r.fmt(-1e-9, "N", 2) == "0.00" and r.fmt(-0.004, "N", 2) == "0.00"
    assert r.fmt(-0.006, "N", 2) == "-0.01"
    assert r.fmt_uncertain(42.50636, 0.52752, "N", 2) == "42.51 ± 0.53"
    assert r.fmt_uncertain(19.8356, 0.0101, "N", 2) == "19.836 ± 0.010"
    assert r.fmt_pct(-0.123) == "-0.1 %"


# ---------------------------------------------------------------- the report only formats
# (that it imports no physics and not the config: tests/test_layering.py)
# The packages whose work is done before the summary: physics, and the study config.
UPSTREAM = ("solver.ship", "solver.dem", "solver.ice", "solver.flow", "solver.simulate",
            "solver.config")


@pytest.mark.slow
def test_report_renders_from_the_summary_and_case_files_alone(report, tmp_path):
    """No study config goes in: the study's name, description and parts come from summary.nc
    (an edit there shows), and a fresh interpreter renders without loading any upstream
    package."""
    import inspect
    import json

    import xarray as xr

    assert list(inspect.signature(render_report).parameters) == [
        "summary_nc", "case_files", "out_html", "published_yaml"]
    path, _, files, _ = report
    summary = xr.load_dataset(path.parent.parent / "results" / "quick" / "summary.nc")
    summary.attrs["study_description"] = "Known only to this summary."
    summary.to_netcdf(tmp_path / "summary.nc")
    script = (
        "import json, sys\n"
        "from solver.report import render_report\n"
        f"files = json.loads({json.dumps(json.dumps(files, default=str))})\n"
        f"render_report({str(tmp_path / 'summary.nc')!r}, files, {str(tmp_path / 'r.html')!r}, "
        f"{str(PUBLISHED)!r})\n"
        f"print(json.dumps(sorted(m for m in sys.modules if m.startswith({UPSTREAM!r}))))\n")
    proc = subprocess.run([sys.executable, "-c", script], capture_output=True, text=True,
                          cwd=tmp_path, timeout=600)
    assert proc.returncode == 0, proc.stderr[-3000:]
    assert json.loads(proc.stdout.splitlines()[-1]) == []
    text = (tmp_path / "r.html").read_text(encoding="utf-8")
    assert "Known only to this summary." in text and "Study <code>quick</code>" in text
    for title in ("Named cases", "Sweep: shape", "Sweep: modulus", "Sweep: rudder"):
        assert f"<h2>{title}</h2>" in text, title


def test_report_files_are_package_data():
    """Every template, stylesheet and text of solver/report is declared package data, so the
    report renders from an installed `solver`."""
    import fnmatch
    import tomllib

    declared = tomllib.loads((ROOT / "pyproject.toml").read_text())["tool"]["setuptools"][
        "package-data"]["solver.report"]
    here = ROOT / "solver" / "report"
    data = [p.relative_to(here).as_posix() for p in here.rglob("*")
            if p.is_file() and p.suffix not in (".py", ".pyc")]
    assert {"templates/report.html.j2", "style.css", "model_limits.html"} <= set(data)
    for name in data:
        assert any(fnmatch.fnmatch(name, pattern) for pattern in declared), name


def test_model_limits_say_one_thing_about_roll():
    """solver/ship holds roll level (GM_T about -0.008 m); heave and pitch are hydrostatic."""
    text = (ROOT / "solver" / "report" / "model_limits.html").read_text(encoding="utf-8")
    assert "roll is held level" in text and "Heave and pitch ride on hydrostatic springs" in text
    assert "roll and pitch follow" not in text and "restrained" not in text


# ---------------------------------------------------------------- headless Chromium
@pytest.fixture(scope="session")
def chromium():
    """Debian's chromium; installed with apt-get when missing (root, fresh Debian 12 in CI).
    Skips with the reason when it cannot be had, except under CI=true, where it fails."""
    found = shutil.which("chromium") or shutil.which("chromium-browser")
    if found:
        return found
    reason = "chromium is not installed"
    if shutil.which("apt-get") and hasattr(os, "geteuid") and os.geteuid() == 0:
        env = dict(os.environ, DEBIAN_FRONTEND="noninteractive")
        try:
            subprocess.run(["apt-get", "update"], env=env, capture_output=True, timeout=900, check=True)
            subprocess.run(["apt-get", "install", "-y", "--no-install-recommends", "chromium"],
                           env=env, capture_output=True, timeout=1800, check=True)
        except (subprocess.SubprocessError, OSError) as err:
            tail = getattr(err, "stderr", b"") or b""
            reason = f"apt-get install chromium failed: {err} {tail[-500:].decode(errors='replace')}"
        found = shutil.which("chromium")
        if found:
            return found
    else:
        reason += " and apt-get (as root) is not available to install it"
    if os.environ.get("CI", "").lower() == "true":
        pytest.fail(reason)
    pytest.skip(reason)


def _chromium(binary, tmp_path, *args):
    cmd = [binary, "--headless=new", "--disable-gpu", "--no-sandbox", "--disable-dev-shm-usage",
           "--no-first-run", "--no-default-browser-check", "--disable-extensions",
           f"--user-data-dir={tmp_path / 'chromium-profile'}", "--enable-logging=stderr", "--v=0",
           "--virtual-time-budget=10000", *args]
    return subprocess.run(cmd, capture_output=True, text=True, timeout=120)


@pytest.mark.slow
def test_report_loads_in_headless_chromium(report, chromium, tmp_path):
    path, text, _, _ = report
    n_imgs = text.count("<img ")
    proc = _chromium(chromium, tmp_path, "--dump-dom", path.as_uri())
    assert proc.returncode == 0, proc.stderr[-2000:]
    # the page's own check (a script at its end) marks <html> once every image decoded
    root = re.search(r"<html[^>]*>", proc.stdout).group(0)
    assert f'data-images-total="{n_imgs}"' in root, root
    assert 'data-images-ok="true"' in root, root
    # any console message (errors and warnings included) is a failure: the page logs nothing
    console = [line for line in proc.stderr.splitlines() if ":CONSOLE" in line]
    assert not console, console

    shot = tmp_path / "report.png"
    proc = _chromium(chromium, tmp_path, "--hide-scrollbars", f"--screenshot={shot}",
                     "--window-size=1280,4000", path.as_uri())
    assert proc.returncode == 0 and shot.is_file(), proc.stderr[-2000:]
    assert shot.read_bytes().startswith(PNG_MAGIC)
    import matplotlib.image as mpimg
    pixels = mpimg.imread(shot)
    assert pixels.shape[:2] == (4000, 1280)
    assert float(np.std(pixels[..., :3])) > 0.05     # not a blank page
    keep = os.environ.get("REPORT_SCREENSHOT")
    if keep:
        shutil.copy(shot, keep)


def test_the_physics_switch_table_says_what_each_ice_case_used():
    """Each switch's value comes from the runs' case configs (the schema default where a case
    leaves it out), with the cases named where they differ; open-water runs are left out."""
    import json

    class Run:  # only .attrs is read
        def __init__(self, case):
            self.attrs = {"case_config": json.dumps(case)}

    runs = {"S-r0": Run({"ice": {"shape": "square"}, "contact": {"hull_edge_contact": True},
                         "water": {"free_surface": "double_body"}, "ship": {}}),
            "S-old-r0": Run({"ice": {"shape": "square"}, "contact": {}, "water": {}, "ship": {}}),
            "V2": Run({"ice": None, "contact": {"hull_edge_contact": "never read"}}),
            "missing": None}
    rows = {r["key"]: r for r in report_module._physics_switches(runs)}
    assert rows["contact.hull_edge_contact"]["used"] == ["false: S-old-r0", "true: S-r0"]
    assert rows["water.free_surface"]["used"] == ["flat: S-old-r0", "double_body: S-r0"]
    assert rows["ship.hull_pressure"]["used"] == ["none (every ice case)"]
    assert rows["water.free_surface"]["default"] == "flat"
    assert rows["contact.hull_edge_contact"]["default"] == "false"
    assert "zeta" in rows["water.free_surface"]["description"]
    assert report_module._physics_switches({"V2": runs["V2"]}) == []


@pytest.mark.slow
def test_the_report_lists_the_physics_switches(report):
    _, text, _, _ = report
    assert 'id="model-switches"' in text and 'href="#model-switches"' in text
    for key in report_module.PHYSICS_SWITCHES:
        assert f"<code>{key}</code>" in text, key


def test_the_total_wall_time_counts_a_batch_once():
    """A batch's run.nc files each carry the batch's wall time (provenance_batch): the
    report's total adds it once, beside the runs of a job each."""
    import types

    import xarray as xr

    from solver.report.report import _provenance

    batch = '["R-r0", "R-r1"]'
    runs = {"R-r0": xr.Dataset(attrs={"provenance_wall_time_s": 10.0, "provenance_batch": batch}),
            "R-r1": xr.Dataset(attrs={"provenance_wall_time_s": 10.0, "provenance_batch": batch}),
            "V2": xr.Dataset(attrs={"provenance_wall_time_s": 3.0})}
    members = {"R": ["R-r0", "R-r1"], "V2": ["V2"]}
    summary = types.SimpleNamespace(labels=list(members), members=members.get, ds=xr.Dataset())
    got = _provenance(summary, runs)
    assert got["total_wall"] == "13.0" and len(got["runs"]) == 3
