#!/usr/bin/env python3
"""A 1M-triangle channel from Python against the command line, in the same run (docs/python.md,
"Speed").

    bench_channel.py BUILD_DIR [VIEWS] [REPEATS]

Writes a 708 x 708 synthetic DEM (ESRI ASCII grid, 1 002 528 triangles) to a scratch folder, then
runs, alternately and REPEATS times (default 3): `terrainfo channel --dem DEM --views VIEWS
(default hemisphere:162) --threads 2 --quiet --out DIR`, terrainfo.channel(DEM, VIEWS,
threads=2, out=DIR) and terrainfo.channel(DEM, VIEWS, threads=2) (in memory), each reading the DEM
itself. Prints each wall time and CPU time (user + system: the CLI's process, Python's own
process during the call) and their medians; on a machine shared with other work the CPU times
are the steadier comparison. The Python module comes from BUILD_DIR/python.
"""
import math
import resource
import os
import shutil
import statistics
import subprocess
import sys
import tempfile
import time


def write_dem(path, n=708):
    with open(path, "w") as f:
        f.write("ncols %d\nnrows %d\nxllcorner 500000\nyllcorner 4000000\ncellsize 10\n"
                "NODATA_value -9999\n" % (n, n))
        for r in range(n):
            y = r / n
            f.write(" ".join("%.3f" % (300 * math.sin(6.1 * x + 2.3 * y) * math.cos(4.7 * y)
                                       + 80 * math.sin(23 * x * y) + 40 * math.cos(31 * x))
                             for x in (c / n for c in range(n))))
            f.write("\n")


def main():
    build = os.path.abspath(sys.argv[1])
    views = sys.argv[2] if len(sys.argv) > 2 else "hemisphere:162"
    repeats = int(sys.argv[3]) if len(sys.argv) > 3 else 3
    sys.path.insert(0, os.path.join(build, "python"))
    import terrainfo
    cli = os.path.join(build, "bin", "terrainfo")
    work = tempfile.mkdtemp(prefix="terrainfo-bench-")
    try:
        dem = os.path.join(work, "dem.asc")
        write_dem(dem)
        print("DEM: %s, %d triangles; views %s; threads 2" %
              (dem, terrainfo.load_dem(dem).num_triangles, views), flush=True)
        times = {"cli": [], "python_out": [], "python_memory": []}
        cpu = {k: [] for k in times}

        def cpu_of(who):
            u = resource.getrusage(who)
            return u.ru_utime + u.ru_stime

        for k in range(repeats):
            out = os.path.join(work, "cli%d" % k)
            t, c = time.perf_counter(), cpu_of(resource.RUSAGE_CHILDREN)
            subprocess.run([cli, "channel", "--dem", dem, "--views", views, "--threads", "2",
                            "--quiet", "--out", out], check=True)
            times["cli"].append(time.perf_counter() - t)
            cpu["cli"].append(cpu_of(resource.RUSAGE_CHILDREN) - c)
            t, c = time.perf_counter(), cpu_of(resource.RUSAGE_SELF)
            terrainfo.channel(dem, views, threads=2, out=os.path.join(work, "py%d" % k))
            times["python_out"].append(time.perf_counter() - t)
            cpu["python_out"].append(cpu_of(resource.RUSAGE_SELF) - c)
            t, c = time.perf_counter(), cpu_of(resource.RUSAGE_SELF)
            r = terrainfo.channel(dem, views, threads=2)
            times["python_memory"].append(time.perf_counter() - t)
            cpu["python_memory"].append(cpu_of(resource.RUSAGE_SELF) - c)
            del r
            print("run %d: " % (k + 1) + ", ".join(
                "%s %.2f s (cpu %.2f s)" % (name, times[name][-1], cpu[name][-1])
                for name in times), flush=True)
        for label, table in (("wall", times), ("cpu", cpu)):
            med = {k: statistics.median(v) for k, v in table.items()}
            print("medians (%s): cli %.2f s, python(out) %.2f s (%+.1f %%), python(memory) "
                  "%.2f s (%+.1f %%)" % (label, med["cli"], med["python_out"],
                                         100 * (med["python_out"] / med["cli"] - 1),
                                         med["python_memory"],
                                         100 * (med["python_memory"] / med["cli"] - 1)))
    finally:
        shutil.rmtree(work, ignore_errors=True)


if __name__ == "__main__":
    main()
