"""Fixtures of the Python module's tests (docs/python.md): the CLI, the sample DEM, one channel
run of the CLI and of Python on the same inputs, and the dependency rule of the project: a test
whose dependency `bash setup.sh test` installs fails under TERRAINFO_REQUIRE_TEST_DEPS=1 when it
is missing, and skips saying why otherwise."""
import os
import subprocess

import pytest

SOURCE_DIR = os.environ.get("TERRAINFO_SOURCE_DIR",
                            os.path.abspath(os.path.join(os.path.dirname(__file__), "..", "..")))
SAMPLE_DEM = os.path.join(SOURCE_DIR, "samples", "jacksboro_fault_dem.tif")
SAMPLE_ORTHO = os.path.join(SOURCE_DIR, "samples", "jacksboro_orthophoto_utm.tif")
# Small enough for seconds per run, large enough for thousands of seen triangles.
VIEWS = "hemisphere:42"
RESOLUTION = "160"


def missing_dep(why):
    """Fails (TERRAINFO_REQUIRE_TEST_DEPS=1) or skips the test: `why` names what is missing."""
    if os.environ.get("TERRAINFO_REQUIRE_TEST_DEPS") == "1":
        pytest.fail("a dependency bash setup.sh test installs is missing: " + why)
    pytest.skip(why)


def require_scipy():
    try:
        import scipy.sparse  # noqa: F401
    except ImportError:
        missing_dep("SciPy not found (apt-get install python3-scipy, or bash setup.sh test)")


def tool_env():
    """The environment for tools other than Python and the CLI (no sanitizer runtime)."""
    env = dict(os.environ)
    env.pop("LD_PRELOAD", None)
    return env


@pytest.fixture(scope="session")
def cli():
    path = os.environ.get("TERRAINFO_CLI")
    if not path or not os.access(path, os.X_OK):
        pytest.fail("TERRAINFO_CLI does not name the terrainfo binary (run through ctest)")
    return path


def run_cli(cli, *args):
    r = subprocess.run([cli] + list(args), capture_output=True, text=True)
    if r.returncode != 0:
        raise AssertionError("terrainfo %s failed (%d): %s" % (" ".join(args), r.returncode,
                                                                r.stderr))
    return r


@pytest.fixture(scope="session")
def terrainfo():
    import terrainfo as module
    return module


@pytest.fixture(scope="session")
def dem(terrainfo):
    return terrainfo.load_dem(SAMPLE_DEM)


@pytest.fixture(scope="session")
def cli_run(cli, tmp_path_factory):
    """`terrainfo channel` on the sample DEM, with the channel kept."""
    out = str(tmp_path_factory.mktemp("cli") / "result")
    run_cli(cli, "channel", "--dem", SAMPLE_DEM, "--views", VIEWS, "--resolution", RESOLUTION,
            "--threads", "2", "--keep-channel", "--quiet", "--out", out)
    return out


@pytest.fixture(scope="session")
def py_run(terrainfo, dem):
    """The same channel from Python, in memory, with the channel kept."""
    return terrainfo.channel(dem, VIEWS, resolution_px=int(RESOLUTION), threads=2,
                             keep_channel=True)
