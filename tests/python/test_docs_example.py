"""docs/python.md's worked example runs as written, from a folder laid out as the repository's
root (samples/), and makes what it says."""
import contextlib
import io
import os
import re

from conftest import SOURCE_DIR


def example_code():
    with open(os.path.join(SOURCE_DIR, "docs", "python.md"), encoding="utf-8") as f:
        text = f.read()
    blocks = re.findall(r"^```python\n(.*?)^```", text, flags=re.S | re.M)
    assert blocks, "docs/python.md has no python example"
    return "\n".join(blocks)


def test_worked_example_runs(tmp_path, monkeypatch):
    os.symlink(os.path.join(SOURCE_DIR, "samples"), tmp_path / "samples")
    monkeypatch.chdir(tmp_path)
    out = io.StringIO()
    with contextlib.redirect_stdout(out):
        exec(compile(example_code(), "docs/python.md", "exec"), {"__name__": "__docs__"})
    printed = out.getvalue()
    assert "277264 triangles" in printed
    assert re.search(r"I\(V;Z\) = \d+\.\d{4} bits", printed)
    ranks = re.findall(r"^(\d+) hemisphere162_\d{4} coverage", printed, flags=re.M)
    assert 1 <= len(ranks) <= 10
    assert "orthophoto_enhanced.tif" in printed
    assert (tmp_path / "py-result" / "channel.tfc").exists()
    assert (tmp_path / "py-enhanced" / "orthophoto_enhanced.tif").exists()
    try:
        import matplotlib  # noqa: F401
    except ImportError:
        assert "matplotlib not installed" in printed
    else:
        assert (tmp_path / "i2.png").stat().st_size > 0
