#!/usr/bin/env python3
"""Every example command of README.md and docs/*.md runs as written.

    run_doc_examples.py TERRAINFO SRCROOT WORKDIR [DOC.md ...]

Reads the code blocks (``` fences, and blocks indented by four spaces after a blank line) of
README.md and docs/*.md (or only the named files), and runs every line that starts with
`terrainfo SUBCOMMAND` (a `\\` at the end of a line continues it; `# ...` comments are dropped),
with TERRAINFO in place of `terrainfo`, in order, in a scratch folder per page
(WORKDIR/<page>/) where the inputs the examples name exist (PLACEHOLDERS below: dem.tif is the
sample DEM, poses.csv the sample survey, ...), so that result/, flight/, ... are made by the
page's earlier examples. An example that exits non-zero fails the test, with its page, line,
command and stderr.

Not run, and printed as such:
- synopses (a line with [ ] ( ) |, `...` or an upper-case metavar such as DIR or SPEC);
- program output quoted in a block (`terrainfo: error: ...`, `terrainfo demo: outputs ...`);
- the commands in SKIP, each with its reason (an install, a launcher, a build step). Any other
  command line that runs terrainfo through a path or a launcher (./build/bin/terrainfo, mpirun,
  /usr/bin/time, ...) or is a set-up command (cmake, apt-get, ...) and is not in SKIP fails the
  test: make it runnable as `terrainfo ...` or add it to SKIP with a reason.

After an example of `channel`, `converge` or `views` has run, its --out folder must hold exactly
the files that the *Outputs* table of that command in docs/cli.md lists for it (column
`written`: `always`, or the options that make it written, e.g. `--dem`).
"""

import glob
import os
import re
import shlex
import shutil
import subprocess
import sys
import time

SUBCOMMANDS = ("channel", "demo", "converge", "views", "bestviews", "enhance", "render", "report",
               "tiles")

# Placeholder inputs the examples name, made in every page's scratch folder: name -> source
# (relative to SRCROOT) or a function writing it.
PLACEHOLDERS = {
    "dem.tif": "samples/jacksboro_fault_dem.tif",
    "alps.tif": "samples/jacksboro_fault_dem.tif",
    "poses.csv": "samples/helicopter_survey/poses.csv",
    "cameras.xml": "samples/helicopter_survey/metashape.xml",
    "sparse/0": "samples/helicopter_survey/colmap",           # a COLMAP text model folder
    "odm_project": "samples/helicopter_survey/odm",           # an OpenDroneMap project folder
    "samples": "samples",                                      # `samples/...` as in the checkout
    "outcrop.obj": "write_outcrop_obj",                        # a small open mesh, written below
}

# Commands of the code blocks that are not run here, each with its reason. (pattern, reason):
# the pattern is a regular expression searched in the command line as written.
SKIP = [
    (r"^bash setup\.sh", "installs Debian packages and builds: the set-up, not an example"),
    (r"^TERRAINFO_MPI=1 bash setup\.sh", "installs Open MPI and builds"),
    (r"^cmake -S \. -B build", "configures and builds the project (done by the build that runs this test)"),
    (r"^cmake --install", "installs into a prefix (tests/install/install_test.sh does)"),
    (r"^/opt/terrainfo/bin/terrainfo", "runs an installed prefix (tests/install/install_test.sh does)"),
    (r"^xargs rm -f < build/install_manifest\.txt", "uninstalls a cmake --install"),
    (r"^\(?cd build && cpack", "builds the .deb (tests/install/install_test.sh does)"),
    (r"^apt-get (install|remove)", "installs or removes the .deb (root, apt)"),
    (r"^mpirun ", "needs an MPI build and mpirun (tests/mpi/mpi_equal_test.sh runs channel and "
                  "bestviews under mpirun)"),
    (r"^/usr/bin/time -v build/bin/terrainfo tiles --mesh /tmp/m", "a timing (/usr/bin/time) "
     "of tiles on a 4M or 20M synthetic mesh (tests/tiles/make_big_mesh.py)"),
    (r"^/usr/bin/time ", "a timing (/usr/bin/time) on a synthetic benchmark DEM "
                         "(build/tests/bench/make_synthetic_dem)"),
    (r"^\.?/?build/tests/bench/", "a benchmark binary (-DTERRAINFO_BUILD_BENCH=ON)"),
    (r"^\.?/?build/bin/terrainfo .*--dem (rough|D\b|/tmp/dem1m)",
     "a measurement on a synthetic benchmark DEM (build/tests/bench/make_synthetic_dem)"),
    (r"^([A-Z_]+=\S+ )*bash tests/bench/", "a benchmark or study script (minutes to hours)"),
    (r"^ctest ", "runs tests of the build tree"),
    (r"^node tests/report/browser_test\.mjs", "the browser test (CTest report_browser runs it)"),
]

# First words of a command line that is not a plain `terrainfo ...` example and must be in SKIP.
SHELL_WORDS = ("bash", "sh", "cmake", "cpack", "apt-get", "apt", "xargs", "ctest", "node", "npm",
               "mpirun", "mpiexec", "cd", "(cd", "make", "sudo", "python3", "/usr/bin/time")


def write_outcrop_obj(path):
    """A small open mesh, an outcrop face: a 24 x 16 grid of quads on a steep slope with a ledge,
    with an MTL of one colour; the quads wind counter-clockwise seen from the open side."""
    import math
    nx, ny = 24, 16
    lines = ["# outcrop.obj: written by tests/docs/run_doc_examples.py", "mtllib outcrop.mtl"]
    for j in range(ny + 1):
        for i in range(nx + 1):
            x = 2.0 * i
            z = 1.5 * j
            y = -0.6 * z + 1.2 * math.sin(0.7 * i) * math.cos(0.5 * j) + (3.0 if j > ny // 2 else 0.0)
            lines.append("v %.4f %.4f %.4f" % (x, y, z))
    lines.append("usemtl rock")
    for j in range(ny):
        for i in range(nx):
            a = j * (nx + 1) + i + 1
            b, c, d = a + 1, a + nx + 2, a + nx + 1
            lines.append("f %d %d %d %d" % (a, d, c, b))
    with open(path, "w") as f:
        f.write("\n".join(lines) + "\n")
    with open(os.path.join(os.path.dirname(path), "outcrop.mtl"), "w") as f:
        f.write("newmtl rock\nKd 0.6 0.55 0.5\n")


def code_blocks(text):
    """[(line number, line)] of the lines in code blocks."""
    out = []
    lines = text.split("\n")
    fence = False
    indented = False
    prev_blank = True
    for no, line in enumerate(lines, 1):
        if line.strip().startswith("```"):
            fence = not fence
            indented = False
            prev_blank = False
            continue
        if fence:
            out.append((no, line))
            continue
        if line.startswith("    ") and line.strip() and (indented or prev_blank):
            indented = True
            out.append((no, line[4:]))
        elif line.strip():
            indented = False
        prev_blank = not line.strip()
    return out


def commands(text):
    """[(line number, command)] of the block lines, `\\` continuations joined."""
    cmds = []
    pending = None
    for no, line in code_blocks(text):
        s = line.strip()
        if pending is not None:
            pno, acc = pending
            acc += " " + s
            if acc.endswith("\\"):
                pending = (pno, acc[:-1].rstrip())
            else:
                cmds.append((pno, acc))
                pending = None
            continue
        if s.endswith("\\"):
            pending = (no, s[:-1].rstrip())
        else:
            cmds.append((no, s))
    if pending:
        cmds.append(pending)
    return cmds


def strip_comment(cmd):
    try:
        lex = shlex.shlex(cmd, posix=True, punctuation_chars=False)
        lex.whitespace_split = True
        lex.commenters = "#"
        return list(lex)
    except ValueError:
        return cmd.split()


def is_synopsis(tokens):
    for t in tokens[1:]:
        if any(ch in t for ch in "[]()|") or t == "..." or t.endswith("...") \
                or re.fullmatch(r"[A-Z][A-Z0-9_]*", t):
            return True
    return False


def classify(cmd):
    """('run', tokens) | ('synopsis', None) | ('output', None) | ('skip', reason) |
    ('unlisted', None) | ('other', None)."""
    tokens = strip_comment(cmd)
    if not tokens:
        return ("other", None)
    first = tokens[0]
    if first == "terrainfo":
        if len(tokens) == 1:
            return ("other", None)
        second = tokens[1]
        if second.startswith("["):
            return ("synopsis", None)
        if second in SUBCOMMANDS or second in ("--help", "--version"):
            return ("synopsis", None) if is_synopsis(tokens) else ("run", tokens)
        return ("output", None)  # terrainfo: error: ..., terrainfo demo: outputs ..., versions
    if first.startswith("terrainfo"):
        return ("output", None)
    for pattern, reason in SKIP:
        if re.search(pattern, cmd):
            return ("skip", reason)
    invokes = re.search(r"(^|[\s/])terrainfo(\s|$)", cmd) and (
        first.startswith(("./", "/")) or first in SHELL_WORDS)
    if invokes or first in SHELL_WORDS or first.startswith(("./build", "build/")) \
            or re.match(r"^[A-Z_]+=\S+ ", cmd):
        return ("unlisted", None)
    return ("other", None)


def out_dir(tokens):
    for i, t in enumerate(tokens):
        if t == "--out" and i + 1 < len(tokens):
            return tokens[i + 1]
        if t.startswith("--out="):
            return t[len("--out="):]
    return None


def output_tables(cli_md):
    """{command: [(file names, written cell)]} from the `| file | written | ... |` tables of the
    `## `terrainfo CMD`` sections of docs/cli.md."""
    tables = {}
    current = None
    lines = cli_md.split("\n")
    i = 0
    while i < len(lines):
        line = lines[i]
        m = re.match(r"^## `terrainfo (\w+)`", line)
        if m:
            current = m.group(1)
        elif line.startswith("## "):
            current = None
        if current and line.startswith("|"):
            header = [c.strip().lower() for c in line.strip().strip("|").split("|")]
            j = i + 1
            while j < len(lines) and lines[j].startswith("|"):
                j += 1
            if header[:2] == ["file", "written"]:
                for row in lines[i + 2:j]:
                    cells = [c.strip() for c in row.strip().strip("|").split("|")]
                    names = re.findall(r"`([^`]+)`", cells[0])
                    tables.setdefault(current, []).append((names, cells[1]))
            i = j
            continue
        i += 1
    return tables


def expected_files(table, tokens):
    files = set()
    for names, written in table:
        opts = re.findall(r"`(--[\w-]+)`", written)
        if written.strip().lower() == "always" or any(o in tokens for o in opts):
            files.update(names)
    return files


def prepare(scratch, root):
    if os.path.exists(scratch):
        shutil.rmtree(scratch)
    os.makedirs(scratch)
    for name, src in PLACEHOLDERS.items():
        dst = os.path.join(scratch, name)
        os.makedirs(os.path.dirname(dst) or scratch, exist_ok=True)
        if src == "write_outcrop_obj":
            write_outcrop_obj(dst)
            continue
        path = os.path.join(root, src)
        if os.path.isdir(path):
            shutil.copytree(path, dst)
        else:
            shutil.copyfile(path, dst)


def main():
    if len(sys.argv) < 4:
        print(__doc__.split("\n\n")[1], file=sys.stderr)
        return 2
    binary = os.path.abspath(sys.argv[1])
    root = os.path.abspath(sys.argv[2])
    work = os.path.abspath(sys.argv[3])
    if len(sys.argv) > 4:
        pages = [os.path.relpath(os.path.abspath(p), root) for p in sys.argv[4:]]
    else:
        pages = ["README.md"] + sorted(os.path.relpath(p, root)
                                       for p in glob.glob(os.path.join(root, "docs", "*.md")))
    cli_tables = output_tables(open(os.path.join(root, "docs", "cli.md"), encoding="utf-8").read())
    env = dict(os.environ)
    env.pop("TERRAINFO_SAMPLES", None)  # the binary finds its own (share/ beside it)

    failures = []
    counts = {"run": 0, "synopsis": 0, "output": 0, "skip": 0}
    skipped = []
    t_all = time.time()
    for page in pages:
        text = open(os.path.join(root, page), encoding="utf-8").read()
        cmds = commands(text)
        todo = [(no, cmd, classify(cmd)) for no, cmd in cmds]
        todo = [t for t in todo if t[2][0] != "other"]
        if not todo:
            continue
        scratch = os.path.join(work, page.replace("/", "_").replace(".md", ""))
        prepared = False
        print("== %s" % page)
        for no, cmd, (kind, extra) in todo:
            where = "%s:%d" % (page, no)
            if kind == "synopsis":
                counts["synopsis"] += 1
                print("   synopsis, not run  %s: %s" % (where, cmd))
                continue
            if kind == "output":
                counts["output"] += 1
                continue
            if kind == "skip":
                counts["skip"] += 1
                skipped.append((where, cmd, extra))
                print("   SKIPPED            %s: %s\n                      (%s)" % (where, cmd, extra))
                continue
            if kind == "unlisted":
                failures.append("%s: %s\n    runs a program this test does not run and is not in "
                                "its SKIP list: write it as `terrainfo ...`, or add it to SKIP in "
                                "tests/docs/run_doc_examples.py with the reason" % (where, cmd))
                print("   FAIL (unlisted)    %s: %s" % (where, cmd))
                continue
            tokens = extra
            if not prepared:
                prepare(scratch, root)
                prepared = True
            argv = [binary] + tokens[1:]
            t0 = time.time()
            try:
                p = subprocess.run(argv, cwd=scratch, env=env, stdout=subprocess.PIPE,
                                   stderr=subprocess.PIPE, universal_newlines=True, timeout=600)
                rc, err = p.returncode, p.stderr
            except subprocess.TimeoutExpired as e:
                rc, err = "timeout (600 s)", (e.stderr or b"").decode("utf-8", "replace") \
                    if isinstance(e.stderr, bytes) else (e.stderr or "")
            dt = time.time() - t0
            counts["run"] += 1
            if rc != 0:
                tail = "\n".join("      " + l for l in err.replace("\r", "\n").strip().split("\n")[-12:])
                failures.append("%s: %s\n    exit %s in %s\n%s" % (where, cmd, rc, scratch, tail))
                print("   FAIL %6.1f s      %s: %s" % (dt, where, cmd))
                continue
            print("   ok   %6.1f s      %s: %s" % (dt, where, cmd))
            # The outputs the docs/cli.md table lists for this command.
            sub, out = tokens[1], out_dir(tokens)
            if sub in cli_tables and out:
                want = expected_files(cli_tables[sub], tokens)
                have = set(os.listdir(os.path.join(scratch, out)))
                if want != have:
                    failures.append(
                        "%s: %s\n    wrote %s; the Outputs table of `terrainfo %s` in docs/cli.md "
                        "lists %s for it (missing there: %s; not written: %s)" % (
                            where, cmd, sorted(have), sub, sorted(want),
                            sorted(have - want) or "none", sorted(want - have) or "none"))
                    print("        outputs differ from docs/cli.md")

    print("\n%d examples run, %d synopses and %d quoted outputs not run, %d skipped, in %.0f s" % (
        counts["run"], counts["synopsis"], counts["output"], counts["skip"], time.time() - t_all))
    if skipped:
        print("skipped (SKIP in tests/docs/run_doc_examples.py):")
        for where, cmd, reason in skipped:
            print("  %s: %s -- %s" % (where, cmd, reason))
    if failures:
        print("\n%d failure(s):" % len(failures))
        for f in failures:
            print("- " + f)
        return 1
    return 0


if __name__ == "__main__":
    sys.exit(main())
