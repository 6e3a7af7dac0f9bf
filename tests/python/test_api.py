"""The module's own behaviour: arrays and their layout, view sets, errors as Python exceptions,
the GIL released, Ctrl-C and the progress callback, blending, the writers, the installed
package."""
import json
import os
import subprocess
import sys
import threading
import time
import _thread

import numpy as np
import pytest

from conftest import SAMPLE_DEM, SAMPLE_ORTHO, SOURCE_DIR, tool_env


def test_terrain_arrays_are_read_only_views(dem):
    v, t = dem.vertices, dem.triangles
    assert v.dtype == np.float32 and v.shape == (dem.num_vertices, 3)
    assert t.dtype == np.uint32 and t.shape == (dem.num_triangles, 3)
    assert not v.flags.writeable and not t.flags.writeable
    assert v.base is not None  # no copy: the array views the mesh
    assert int(t.max()) == dem.num_vertices - 1
    g = dem.grid
    assert (g["width"], g["height"]) == (403, 344)
    # Every valid cell owns two triangles (docs/terrain.md): 277264 = 2 x the valid cells.
    ft = g["first_triangle"]
    assert ft.shape == (344, 403)
    assert 2 * int((ft != 0xFFFFFFFF).sum()) == dem.num_triangles
    assert dem.frame["crs_name"] == "EPSG:4269" and dem.frame["local_enu"]
    assert "GEOGCRS" in dem.crs or "GEOGCS" in dem.crs
    assert dem.uvs is None and dem.kind == "dem"


def test_arrays_outlive_their_owner(terrainfo):
    v = terrainfo.load_dem(SAMPLE_DEM).vertices  # the terrain object is gone at once
    assert np.isfinite(v).all() and v.shape[1] == 3


def test_mesh_with_uvs(terrainfo, tmp_path):
    obj = tmp_path / "quad.obj"
    obj.write_text("v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nvt 0 0\nvt 1 0\nvt 1 1\nvt 0 1\n"
                   "f 1/1 2/2 3/3 4/4\n")
    m = terrainfo.load_mesh(str(obj))
    assert m.kind == "mesh" and m.num_triangles == 2 and m.grid is None
    assert m.uvs.shape == (4, 2) and m.triangle_uvs.shape == (2, 3)
    np.testing.assert_array_equal(m.uvs[m.triangle_uvs[0]], [[0, 0], [1, 0], [1, 1]])
    assert terrainfo.load(str(obj)).num_triangles == 2


def test_views_as_arrays(terrainfo, dem):
    v = terrainfo.load_views(dem, "hemisphere:42", resolution_px=200)
    n = len(v)
    assert n == 26 and len(v.names) == n and v.names[0] == "hemisphere42_0000"
    assert v.centers.shape == (n, 3) and v.rotations.shape == (n, 3, 3)
    r = v.rotations
    np.testing.assert_allclose(r @ r.transpose(0, 2, 1), np.broadcast_to(np.eye(3), (n, 3, 3)),
                               atol=1e-12)
    assert np.all(v.sizes == 200)
    assert np.all(v.intrinsics[:, 2] == 100.0)
    centre, radius = v.sphere
    d = np.linalg.norm(v.centers - np.array(centre), axis=1)
    np.testing.assert_allclose(d, 3.0 * radius, rtol=1e-9)  # distance_factor 3
    # The camera looks at the centre: R·(c − C) is on the optical axis (+z).
    look = np.einsum("kij,kj->ki", r, np.array(centre) - v.centers)
    np.testing.assert_allclose(look[:, :2], 0, atol=1e-6 * radius)
    assert np.all(look[:, 2] > 0)


def test_pose_file_views(terrainfo, dem):
    poses = os.path.join(SOURCE_DIR, "samples", "helicopter_survey", "poses.csv")
    v = terrainfo.load_views(dem, poses)
    assert v.photos and len(v) > 10
    assert np.all(v.sizes.max(axis=1) == 1024)


def test_input_errors_raise_with_the_one_line_message(terrainfo, tmp_path):
    with pytest.raises(terrainfo.InputError) as e:
        terrainfo.load_dem(str(tmp_path / "missing.tif"))
    assert isinstance(e.value, ValueError)
    assert str(tmp_path / "missing.tif") in str(e.value) and "\n" not in str(e.value)
    bad = tmp_path / "bad.obj"
    bad.write_text("v 0 0 0\nf 1 2 3\n")
    with pytest.raises(terrainfo.InputError, match="bad.obj"):
        terrainfo.load_mesh(str(bad))


def test_dem_band_nodata_and_z_scale(terrainfo, tmp_path):
    from osgeo import gdal, osr  # python3-gdal (bash setup.sh test installs it)
    path = str(tmp_path / "feet_zero_holes.tif")
    z = (np.add.outer(np.arange(5.0), np.arange(6.0)) * 10 + 1000).astype(np.float32)
    z[0, 0] = z[4, 5] = 0  # holes marked 0, declared nowhere
    ds = gdal.GetDriverByName("GTiff").Create(path, 6, 5, 1, gdal.GDT_Float32)
    ds.SetGeoTransform((500000, 10, 0, 5000000, 0, -10))
    srs = osr.SpatialReference()
    srs.ImportFromEPSG(32633)
    ds.SetProjection(srs.ExportToWkt())
    ds.GetRasterBand(1).WriteArray(z)
    ds = None
    assert terrainfo.load_dem(path).num_triangles == 60
    holes = terrainfo.load_dem(path, nodata=0)
    assert holes.num_triangles == 56
    metres = terrainfo.load_dem(path, nodata=0, z_scale=0.3048)
    np.testing.assert_allclose(metres.frame["origin"][2], 1010 * 0.3048, rtol=1e-6)
    out = tmp_path / "ch"
    terrainfo.channel(metres, "hemisphere:12", resolution_px=64, out=out)
    recorded = json.loads((out / "summary.json").read_text())["input"]
    assert recorded["nodata_given"] and recorded["nodata"] == 0 and recorded["z_scale"] == 0.3048
    with pytest.raises(terrainfo.InputError, match="band 2 does not exist"):
        terrainfo.load_dem(path, band=2)
    for kwargs, field in [(dict(band=0), "band"), (dict(nodata=float("nan")), "nodata"),
                          (dict(z_scale=0.0), "z_scale")]:
        with pytest.raises(terrainfo.FieldError) as e:
            terrainfo.load_dem(path, **kwargs)
        assert e.value.field == field, str(e.value)


def test_measure_agreement_can_be_skipped(terrainfo, dem):
    measured = terrainfo.channel(dem, "hemisphere:12", resolution_px=64)
    assert "spearman_i2" in measured.summary["measured_agreement"]
    skipped = terrainfo.channel(dem, "hemisphere:12", resolution_px=64, measure_agreement=False)
    assert "measured_agreement" not in skipped.summary
    np.testing.assert_array_equal(skipped.polygonal["i2"], measured.polygonal["i2"])


def test_bad_options_raise_field_errors(terrainfo, dem, tmp_path):
    cases = [(dict(area="foo"), "area"), (dict(cull="sideways"), "cull"),
             (dict(engine="gpu"), "engine"), (dict(alpha=1.0), "alpha"),
             (dict(resolution_px=3), "resolution_px"), (dict(threads=-2), "threads"),
             (dict(store_mb=-5), "store_mb")]
    for kwargs, field in cases:
        with pytest.raises(terrainfo.FieldError) as e:
            terrainfo.channel(dem, "hemisphere:12", **kwargs)
        assert e.value.field == field, (kwargs, str(e.value))
        assert str(e.value).startswith(field), str(e.value)
    with pytest.raises(terrainfo.InputError, match="sphere:100"):
        terrainfo.channel(dem, "sphere:100")
    # Nothing is written on error.
    out = tmp_path / "never"
    with pytest.raises(terrainfo.InputError):
        terrainfo.channel(dem, "hemisphere:12", area="foo", out=out)
    assert not out.exists()


def test_best_views_option_errors(terrainfo, py_run):
    with pytest.raises(terrainfo.FieldError) as e:
        terrainfo.best_views(py_run, 0)
    assert e.value.field == "max_views"
    with pytest.raises(terrainfo.FieldError) as e:
        terrainfo.best_views(py_run, 3, score="vq9")
    assert e.value.field == "score"
    with pytest.raises(terrainfo.FieldError) as e:
        terrainfo.best_views(py_run, 3, criterion="quality:2")
    assert e.value.field == "criterion"


def test_channel_file_errors(terrainfo, py_run, tmp_path, dem):
    junk = tmp_path / "junk.tfc"
    junk.write_bytes(b"not a channel file at all")
    with pytest.raises(terrainfo.InputError, match="junk.tfc"):
        terrainfo.read_channel(str(junk))
    good = tmp_path / "good.tfc"
    py_run.channel.write(str(good))
    data = bytearray(good.read_bytes())
    data[len(data) // 2] ^= 0xFF
    bad = tmp_path / "corrupt.tfc"
    bad.write_bytes(bytes(data))
    with pytest.raises(terrainfo.InputError, match="corrupt.tfc"):
        terrainfo.read_channel(str(bad))
    with pytest.raises(terrainfo.IoError) as e:
        py_run.channel.write(str(tmp_path / "no" / "such" / "dir" / "c.tfc"))
    assert isinstance(e.value, OSError)
    quad = tmp_path / "quad.obj"
    quad.write_text("v 0 0 0\nv 1 0 0\nv 1 1 0\nf 1 2 3\n")
    with pytest.raises(terrainfo.InputError):
        py_run.channel.check_mesh(terrainfo.load_mesh(str(quad)))


def test_bad_arrays_raise_and_never_crash(terrainfo, dem, tmp_path):
    n = dem.num_triangles
    path = str(tmp_path / "x.tif")
    for bad in (np.zeros(n - 1), np.zeros((n, 2)), np.array(["a"] * 3), "text", None,
                [[1, 2], [3]]):
        with pytest.raises((terrainfo.InputError, TypeError)):
            terrainfo.write_geotiff(path, dem, bad)
    assert not os.path.exists(path)
    # Another dtype and a non-contiguous array are converted.
    wide = np.zeros((n, 2), dtype=np.float32)
    wide[:, 0] = np.arange(n)
    terrainfo.write_geotiff(path, dem, wide[:, 0], description="index")
    assert os.path.getsize(path) > 0
    with pytest.raises(terrainfo.InputError, match="DEM"):
        quad = tmp_path / "q.obj"
        quad.write_text("v 0 0 0\nv 1 0 0\nv 1 1 0\nf 1 2 3\n")
        terrainfo.write_geotiff(path, terrainfo.load_mesh(str(quad)), [1.0])
    with pytest.raises(TypeError):
        terrainfo.channel(12345)
    with pytest.raises(TypeError):
        terrainfo.channel(dem, "hemisphere:12", resolution_px="big")
    with pytest.raises(TypeError):
        terrainfo.channel(dem, "hemisphere:12", progress=3)
    with pytest.raises(terrainfo.InputError):
        terrainfo.blend(np.zeros((4, 2)), 0.5)
    with pytest.raises(terrainfo.InputError):
        terrainfo.blend(np.zeros((4, 3)), np.zeros(5))
    with pytest.raises(terrainfo.FieldError):
        terrainfo.blend(np.zeros((4, 3)), 0.5, mode="sepia")
    with pytest.raises(terrainfo.InputError):
        terrainfo.equalize_image(np.zeros((4, 4, 3), dtype=np.float64))


def test_gil_is_released_during_channel(terrainfo, dem):
    count = [0]
    stop = threading.Event()

    def spin():
        while not stop.is_set():
            count[0] += 1
            time.sleep(0.001)

    t = threading.Thread(target=spin)
    t.start()
    try:
        start = time.monotonic()
        terrainfo.channel(dem, "hemisphere:42", resolution_px=160, threads=2)
        seconds = time.monotonic() - start
    finally:
        stop.set()
        t.join()
    # The other thread ran all along (about one increment per millisecond while not blocked).
    assert seconds > 0.2
    assert count[0] > 0.2 * seconds * 1000, (count[0], seconds)


def test_progress_callback(terrainfo, dem):
    calls = []
    terrainfo.channel(dem, "hemisphere:42", resolution_px=96, threads=1,
                      progress=lambda done, total: calls.append((done, total)))
    assert calls and calls[-1] == (26, 26)
    assert all(a[0] <= b[0] for a, b in zip(calls, calls[1:]))


def test_progress_callback_raising_stops_the_job(terrainfo, dem, tmp_path):
    class Stop(Exception):
        pass

    def progress(done, total):
        if done >= 1:
            raise Stop()

    out = tmp_path / "stopped"
    with pytest.raises(Stop):
        terrainfo.channel(dem, "hemisphere:162", resolution_px=320, threads=1,
                          progress=progress, out=out)
    assert not out.exists()
    assert not [p for p in os.listdir(tmp_path) if "stopped" in p]  # no staging left


def test_ctrl_c_interrupts_cleanly(terrainfo, dem, tmp_path):
    out = tmp_path / "interrupted"
    timer = threading.Timer(0.5, _thread.interrupt_main)
    timer.start()
    start = time.monotonic()
    with pytest.raises(KeyboardInterrupt):
        terrainfo.channel(dem, "hemisphere:642", resolution_px=640, threads=1, out=out)
    assert time.monotonic() - start < 30  # the job stopped, far from its full run
    timer.join()
    assert not out.exists()
    assert not [p for p in os.listdir(tmp_path) if "interrupted" in p]
    # The module is usable afterwards.
    assert terrainfo.channel(dem, "hemisphere:12", resolution_px=64).summary["views"] > 0


def _interrupted_after(seconds, job):
    """Runs job() with Ctrl-C sent after `seconds`; returns the time until KeyboardInterrupt."""
    timer = threading.Timer(seconds, _thread.interrupt_main)
    timer.start()
    start = time.monotonic()
    try:
        with pytest.raises(KeyboardInterrupt):
            job()
    finally:
        timer.join()
    return time.monotonic() - start


def test_ctrl_c_stops_bestviews_and_enhance_from_a_folder(terrainfo, dem, tmp_path):
    # Jobs that read a folder run no channel: they stop at their own steps (the selection's, the
    # files') and in their parallel loops (core/stop.h), well before their end, and leave nothing.
    kept = tmp_path / "kept"
    terrainfo.channel(dem, "hemisphere:642", resolution_px=640, keep_channel=True, out=kept)
    jobs = {
        "bestviews": lambda out: terrainfo.bestviews(kept, out, max_views=40),
        "enhance": lambda out: terrainfo.enhance(kept, out, measure="obscurance",
                                                 obscurance_rays=128),
    }
    for name, job in jobs.items():
        # Stopped first (its inputs not yet in the page cache), then the full run to compare.
        out = tmp_path / (name + "_stopped")
        stopped = _interrupted_after(0.3, lambda: job(out))
        assert not out.exists(), name
        assert not [p for p in os.listdir(tmp_path) if "stopped" in p], name
        start = time.monotonic()
        job(tmp_path / (name + "_full"))
        full = time.monotonic() - start
        assert full > 1.5, (name, full)  # long enough for an interrupt at 0.3 s to land mid-job
        assert stopped < 0.5 * full, (name, stopped, full)


def test_grey_and_blend_follow_the_method(terrainfo):
    values = np.array([0.0, 1.0, 2.0, 3.0, np.nan])
    g = terrainfo.grey(values, power=2.0, clip=0.0)
    np.testing.assert_allclose(g, [1.0, (2 / 3) ** 2, (1 / 3) ** 2, 0.0, 0.0], atol=1e-15)
    t = np.array([[0.2, 0.4, 0.6], [0.5, 0.5, 0.5], [0.9, 0.1, 0.3]])
    grey = np.array([0.1, 0.5, 0.9])
    # grey mode: T·(1 + w·(g/L − 1)) (texture/blend.h), L given.
    out = terrainfo.blend(t, grey, mode="grey", weight=0.5, mean_grey=0.4)
    np.testing.assert_allclose(out, t * (1 + 0.5 * (grey / 0.4 - 1))[:, None], rtol=1e-14)
    out = terrainfo.blend(t, grey, mode="multiply", opacity=0.7)
    np.testing.assert_allclose(out, 0.3 * t + 0.7 * t * grey[:, None], rtol=1e-14)
    # A strided (non-contiguous) array gives what its contiguous copy gives.
    wide = np.zeros((3, 6))
    wide[:, ::2] = t
    np.testing.assert_array_equal(terrainfo.blend(wide[:, ::2], grey, mode="thermal"),
                                  terrainfo.blend(t, grey, mode="thermal"))
    # uint8 sRGB images keep their shape and type; grey broadcasts.
    img = np.full((4, 5, 3), 128, dtype=np.uint8)
    out = terrainfo.blend(img, np.linspace(0, 1, 5), mode="multiply")
    assert out.dtype == np.uint8 and out.shape == img.shape
    assert out[0, 0, 0] == 0 and out[0, 4, 0] == 128
    eq = terrainfo.equalize_image(np.arange(48, dtype=np.uint8).reshape(4, 4, 3))
    assert eq.shape == (4, 4, 3) and eq.dtype == np.uint8


def test_writers(terrainfo, dem, py_run, cli_run, tmp_path):
    i2 = py_run.polygonal["i2"]
    ply = tmp_path / "m.ply"
    terrainfo.write_ply(str(ply), dem, {"i2": i2}, {"i2": dem.vertex_values(i2)}, quality="i2")
    header = ply.read_bytes()[:2000].split(b"end_header")[0].decode()
    assert "element face %d" % dem.num_triangles in header and "scalar_i2" in header
    assert "quality" in header
    vtp = tmp_path / "m.vtp"
    terrainfo.write_vtp(str(vtp), dem, {"i2": i2})
    assert b"VTKFile" in vtp.read_bytes()[:200]
    png = tmp_path / "g.png"
    terrainfo.write_grey_png(str(png), dem, i2)
    assert png.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    frame = tmp_path / "frame.json"
    terrainfo.write_frame_json(str(frame), dem, {"m.ply": "z-up"})
    assert "m.ply" in frame.read_text()
    cells = dem.cell_values(i2)
    assert cells.shape == (344, 403) and np.isfinite(cells).sum() > 1000
    # The rasters of the CLI's folder, byte for byte, from the same per-triangle field.
    for name, write in (("i2.tif", lambda p: terrainfo.write_geotiff(p, dem, i2, description="i2")),
                        ("i2_grey.png", lambda p: terrainfo.write_grey_png(p, dem, i2))):
        write(str(tmp_path / name))
        with open(os.path.join(cli_run, name), "rb") as a:
            assert a.read() == (tmp_path / name).read_bytes(), name


def test_views_job(terrainfo, dem, tmp_path):
    s = terrainfo.write_views("hemisphere:12", tmp_path / "v", terrain=dem)
    assert s["command"] == "views"
    assert {"cameras.json", "frusta.ply", "footprints.geojson", "summary.json"} <= \
        set(os.listdir(tmp_path / "v"))


def test_enhance_from_a_python_channel_folder(terrainfo, dem, tmp_path):
    r = terrainfo.channel(dem, "hemisphere:12", resolution_px=96, texture=SAMPLE_ORTHO,
                          out=tmp_path / "ch")
    s = terrainfo.enhance(r, tmp_path / "en", mode="multiply", texture_size=512)
    assert "orthophoto_enhanced.tif" in s["outputs"] and s["mode"] == "multiply"
    assert os.path.getsize(tmp_path / "en" / "orthophoto_enhanced.tif") > 0
    with pytest.raises(terrainfo.InputError):
        terrainfo.enhance(terrainfo.channel(dem, "hemisphere:12", resolution_px=64),
                          tmp_path / "x")


def test_installed_package_imports(tmp_path):
    build = os.environ.get("TERRAINFO_BUILD_DIR")
    cmake = os.environ.get("TERRAINFO_CMAKE_COMMAND", "cmake")
    if not build:
        pytest.skip("TERRAINFO_BUILD_DIR not set (run through ctest)")
    prefix = tmp_path / "prefix"
    subprocess.run([cmake, "--install", build, "--prefix", str(prefix), "--component", "python"],
                   check=True, capture_output=True, env=tool_env())
    site = prefix / "lib" / "python3" / "dist-packages"
    assert (site / "terrainfo" / "__init__.py").exists()
    env = dict(os.environ, PYTHONPATH=str(site))
    r = subprocess.run([sys.executable, "-c",
                        "import terrainfo; print(terrainfo.__file__); "
                        "print(terrainfo.load_dem(%r).num_triangles)" % SAMPLE_DEM],
                       capture_output=True, text=True, env=env, cwd=str(tmp_path))
    assert r.returncode == 0, r.stderr
    lines = r.stdout.split()
    assert lines[0].startswith(str(site)) and lines[1] == "277264"
