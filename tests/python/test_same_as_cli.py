"""The Python module gives the command line's numbers: the same inputs and options, the same
CSV columns bit for bit, the same summary figures, the same channel file content and the same
best views."""
import csv
import json
import math
import os

import numpy as np
import pytest

from conftest import RESOLUTION, SAMPLE_DEM, VIEWS, require_scipy, run_cli


def read_csv(path):
    with open(path, newline="") as f:
        rows = list(csv.reader(f))
    return rows[0], rows[1:]


def column(header, rows, name):
    k = header.index(name)
    # 17 significant digits: float() gives back the double that was written; empty = unseen.
    return np.array([float(r[k]) if r[k] != "" else math.nan for r in rows])


def same_bits(a, b):
    a = np.asarray(a, dtype=np.float64)
    b = np.asarray(b, dtype=np.float64)
    return a.shape == b.shape and np.array_equal(a.view(np.uint64), b.view(np.uint64))


def test_polygonal_columns_bit_for_bit(cli_run, py_run):
    header, rows = read_csv(os.path.join(cli_run, "polygonal.csv"))
    assert len(rows) == py_run.terrain.num_triangles
    for name in ("p", "i1", "i2", "i3", "i1_tsallis", "i2_tsallis"):
        cli = column(header, rows, name)
        py = py_run.polygonal[name]
        assert np.array_equal(np.isnan(cli), np.isnan(py)), name
        assert same_bits(np.nan_to_num(cli, nan=0.0), np.nan_to_num(py, nan=0.0)), name
    seen = column(header, rows, "seen").astype(bool)
    assert np.array_equal(seen, py_run.polygonal["seen"])
    assert seen.sum() > 1000


def test_viewpoint_columns_bit_for_bit(cli_run, py_run):
    header, rows = read_csv(os.path.join(cli_run, "viewpoints.csv"))
    assert [r[header.index("name")] for r in rows] == py_run.views.names
    for name in ("p", "vmi", "i2", "i3", "vq1", "vq2", "vq3"):
        cli = column(header, rows, name)
        py = py_run.viewpoints[name]
        assert np.array_equal(np.isnan(cli), np.isnan(py)), name
        assert same_bits(np.nan_to_num(cli, nan=0.0), np.nan_to_num(py, nan=0.0)), name
    for k, axis in enumerate("xyz"):
        assert same_bits(column(header, rows, axis), py_run.views.world_centers[:, k])


def test_csv_files_written_from_python_equal_the_cli_files(cli_run, py_run, tmp_path):
    for name, write in (("polygonal.csv", py_run.write_polygonal_csv),
                        ("viewpoints.csv", py_run.write_viewpoints_csv),
                        ("cameras.json", py_run.views.write_cameras_json)):
        write(str(tmp_path / name))
        with open(os.path.join(cli_run, name), "rb") as a, open(tmp_path / name, "rb") as b:
            assert a.read() == b.read(), name


def test_summary_figures(cli_run, py_run):
    with open(os.path.join(cli_run, "summary.json")) as f:
        cli = json.load(f)
    py = py_run.summary
    for key in ("mutual_information_bits", "entropy_views_bits", "entropy_triangles_bits",
                "tsallis_mutual_information_nats", "total_area_pixels", "nonzeros",
                "seen_triangles", "triangles", "views", "area_mode", "engine", "cull"):
        assert py[key] == cli[key], key
    assert "outputs" not in py  # nothing was written


def test_written_folder_equals_cli_folder(terrainfo, dem, cli_run, tmp_path):
    out = tmp_path / "py"
    r = terrainfo.channel(dem, VIEWS, resolution_px=int(RESOLUTION), threads=2,
                          keep_channel=True, out=out)
    assert r.out == str(out)
    with open(out / "summary.json") as f:
        outputs = json.load(f)["outputs"]
    with open(os.path.join(cli_run, "summary.json")) as f:
        assert outputs == json.load(f)["outputs"]
    for name in ("polygonal.csv", "viewpoints.csv", "cameras.json", "channel.tfc", "frame.json"):
        with open(os.path.join(cli_run, name), "rb") as a, open(out / name, "rb") as b:
            assert a.read() == b.read(), name


def test_channel_file_of_the_cli_opens_in_python(terrainfo, cli_run, py_run, dem):
    c = terrainfo.read_channel(cli_run)  # the folder: its channel.tfc
    k = py_run.channel
    assert (c.num_views, c.num_triangles, c.nonzeros) == (k.num_views, k.num_triangles,
                                                          k.nonzeros)
    assert np.array_equal(c.indptr, k.indptr)
    assert np.array_equal(c.indices, k.indices)
    assert same_bits(c.data, k.data)
    assert same_bits(c.totals, py_run.view_totals)
    assert c.mesh_fingerprint == k.mesh_fingerprint
    assert c.metadata == k.metadata
    assert c.names == py_run.views.names
    c.check_mesh(dem)


def test_channel_file_written_by_python_round_trips_and_opens_in_the_cli(terrainfo, cli, py_run,
                                                                         tmp_path):
    path = str(tmp_path / "python.tfc")
    py_run.channel.write(path)
    back = terrainfo.read_channel(path)
    assert np.array_equal(back.indptr, py_run.channel.indptr)
    assert np.array_equal(back.indices, py_run.channel.indices)
    assert same_bits(back.data, py_run.channel.data)
    assert same_bits(back.totals, py_run.channel.totals)
    # The CLI selects from the file Python wrote as Python does.
    out = str(tmp_path / "best")
    run_cli(cli, "bestviews", "--channel", path, "--n", "6", "--criterion", "quality:0.3",
            "--quiet", "--out", out)
    best = terrainfo.best_views(back, 6, criterion="quality:0.3")
    header, rows = read_csv(os.path.join(out, "bestviews.csv"))
    assert [int(r[header.index("view")]) for r in rows] == list(best["views"])
    assert [r[header.index("name")] for r in rows] == best["names"]
    for name in ("gain", "cumulative_gain", "coverage"):
        assert same_bits(column(header, rows, name), best[name]), name


@pytest.mark.parametrize("score,criterion", [("vq1", "quality:0.5"), ("vq2", "any"),
                                             ("vq3", "quality:0.8")])
def test_best_views_equal_the_cli(terrainfo, cli, cli_run, py_run, tmp_path, score, criterion):
    out = str(tmp_path / "best")
    run_cli(cli, "bestviews", "--channel", cli_run, "--n", "8", "--score", score,
            "--criterion", criterion, "--coverage", "0.99", "--quiet", "--out", out)
    best = terrainfo.best_views(py_run, 8, score=score, criterion=criterion,
                                coverage_target=0.99)
    header, rows = read_csv(os.path.join(out, "bestviews.csv"))
    assert len(rows) == len(best["views"]) > 0
    assert [int(r[header.index("view")]) for r in rows] == list(best["views"])
    for name in ("gain", "cumulative_gain", "coverage"):
        assert same_bits(column(header, rows, name), best[name]), name
    with open(os.path.join(out, "summary.json")) as f:
        summary = json.load(f)
    assert summary["stop_reason"] == best["stop_reason"]


def test_bestviews_job_writes_the_cli_folder(terrainfo, cli, cli_run, tmp_path):
    a, b = str(tmp_path / "cli"), str(tmp_path / "py")
    run_cli(cli, "bestviews", "--channel", cli_run, "--n", "5", "--quiet", "--out", a)
    summary = terrainfo.bestviews(cli_run, b, max_views=5)
    assert summary["stop_reason"]
    with open(os.path.join(a, "bestviews.csv"), "rb") as x, \
            open(os.path.join(b, "bestviews.csv"), "rb") as y:
        assert x.read() == y.read()


def test_sparse_matrix_sums_are_the_totals(py_run):
    require_scipy()
    import scipy.sparse
    a = py_run.channel.to_csr()
    assert isinstance(a, scipy.sparse.csr_matrix)
    assert a.shape == (len(py_run.views), py_run.terrain.num_triangles)
    assert a.nnz == py_run.summary["nonzeros"]
    rows = np.asarray(a.sum(axis=1)).ravel()
    np.testing.assert_allclose(rows, py_run.view_totals, rtol=1e-12, atol=0)
    # Column sums S_z = p(z)·A; unseen triangles have none.
    cols = np.asarray(a.sum(axis=0)).ravel()
    total = py_run.summary["total_area_pixels"]
    p = py_run.polygonal["p"]
    seen = py_run.polygonal["seen"]
    np.testing.assert_allclose(cols[seen], p[seen] * total, rtol=1e-12, atol=0)
    assert np.all(cols[~seen] == 0)
    assert math.isclose(rows.sum(), total, rel_tol=1e-12)


def test_other_options_reach_the_job(terrainfo, cli, dem, tmp_path):
    out = str(tmp_path / "cli")
    args = ["--views", "sphere:12", "--resolution", "96", "--area", "pixels", "--cull", "none",
            "--alpha", "1.5", "--distance", "4", "--engine", "raster"]
    run_cli(cli, "channel", "--dem", SAMPLE_DEM, *args, "--quiet", "--out", out)
    r = terrainfo.channel(dem, "sphere:12", resolution_px=96, area="pixels", cull="none",
                          alpha=1.5, distance_factor=4.0, engine="raster")
    assert r.summary["area_mode"] == "pixels" and r.summary["cull"] == "none"
    assert r.summary["tsallis_alpha"] == 1.5
    header, rows = read_csv(os.path.join(out, "polygonal.csv"))
    for name in ("i2", "i2_tsallis"):
        assert same_bits(np.nan_to_num(column(header, rows, name)),
                         np.nan_to_num(r.polygonal[name])), name
