#!/usr/bin/env python3
"""Strong-scaling model of `mpirun -np K terrainfo channel` to 64 ranks (docs/mpi.md).

    python3 tests/bench/mpi_scaling_model.py

The inputs are the figures measured on the 2-core development machine (docs/mpi.md, "Measured");
edit them to model another machine. Per view, one thread, 640 px, analytic areas:
render time t_v(|Z|) = a + b·|Z| (fitted to the 1M-triangle terrain measured here and the 4M one
of docs/performance.md, 3.30× its time), nnz(|Z|) = f·|Z| nonzeros.

--mpi-accumulate sums: each rank accumulates its own views; the 6·|Z| sums (V = 48·|Z| bytes) go
up a binomial tree (⌈log2 K⌉ steps, each a transfer of V and an addition of V at memory speed M)
and come back down as a broadcast (⌈log2 K⌉ transfers of V):
    R(K) = ⌈log2 K⌉·(2·V/B + V/M),   T(K) = N·(t_v + t_e)/K + R(K) + T_write
The reduction dominates from the smallest K with R(K) > N·t_v/K.

--mpi-accumulate rows (default, bitwise): rank 0 receives every other rank's rows (28 bytes per
nonzero: id, area, log2 a, a^α) and adds every view in view order at t_acc per nonzero, so pass 1
cannot go faster than N·nnz·(t_acc + 28/B):
    T1(K) = max(N·t_v/K, N·nnz·(t_acc + 28/B)),  saturating at K* = t_v / (nnz·(t_acc + 28/B)).
"""
import math

VIEWS = 341               # hemisphere:642 (views that see the terrain)
T_VIEW_1M = 22.53 / 341   # s per view, pass 1, 1M triangles, 1 thread (measured: 22.53 s)
RATIO_4M = 3.30           # 4M-triangle terrain / 1M (docs/performance.md: 116.29 s / 35.20 s)
T_EVAL_1M = 1.20 / 341    # s per view, pass 2 from the store (measured: 1.20 s)
T_WRITE_1M = 0.85         # s, rank 0 writes the outputs on one thread (measured, series J–M), ∝ |Z|
NNZ_PER_TRIANGLE = 258.29e6 / 341 / 1.0025e6  # nonzeros per view per triangle (measured)
T_ACC = 22e-9             # s per nonzero of AddView on rank 0 during a 2-rank job (measured:
                          # 5.63 s for 341 views; 11 ns alone on a quiet core)
ADD_BANDWIDTH = 5e9       # bytes/s of sums added per tree step (memory-bound, assumed)
NETWORKS = {"10 GbE (1.25 GB/s)": 1.25e9, "100 Gb/s IB (12.5 GB/s)": 12.5e9}
TRIANGLES = [1_000_000, 20_000_000, 100_000_000]
RANKS = [1, 2, 4, 8, 16, 32, 64]


def t_view(z):
    b = (RATIO_4M - 1) * T_VIEW_1M / 3e6
    return T_VIEW_1M - b * 1e6 + b * z


def reduce_seconds(z, k, bandwidth):
    v = 48.0 * z
    return math.ceil(math.log2(k)) * (2 * v / bandwidth + v / ADD_BANDWIDTH) if k > 1 else 0.0


def sums_time(z, k, bandwidth):
    scale = z / 1e6
    return VIEWS * (t_view(z) + T_EVAL_1M * scale) / k + reduce_seconds(z, k, bandwidth) + \
        T_WRITE_1M * scale


def rows_time(z, k, bandwidth):
    scale = z / 1e6
    floor = VIEWS * NNZ_PER_TRIANGLE * z * (T_ACC + 28.0 / bandwidth) if k > 1 else 0.0
    return max(VIEWS * t_view(z) / k, floor) + VIEWS * T_EVAL_1M * scale / k + T_WRITE_1M * scale


def crossover(z, bandwidth, limit=1 << 16):
    for k in range(2, limit):
        if reduce_seconds(z, k, bandwidth) > VIEWS * t_view(z) / k:
            return k
    return None


def main():
    for z in TRIANGLES:
        print(f"\n|Z| = {z / 1e6:g}M: t_v = {t_view(z):.3f} s/view, N·t_v = {VIEWS * t_view(z):.0f} s, "
              f"V = 48·|Z| = {48 * z / 1e6:.0f} MB, nnz/view = {NNZ_PER_TRIANGLE * z / 1e6:.2f} M")
        for net, bw in NETWORKS.items():
            k_star = crossover(z, bw)
            rows_k = t_view(z) / (NNZ_PER_TRIANGLE * z * (T_ACC + 28.0 / bw))
            print(f"  {net}: sums: R(64) = {reduce_seconds(z, 64, bw):.2f} s, reduction dominates "
                  f"from K = {k_star}; rows: rank 0 saturates at K* = {rows_k:.1f}")
            print("    sums T(K): " + ", ".join(f"{k}: {sums_time(z, k, bw):.1f}" for k in RANKS))
            print("    rows T(K): " + ", ".join(f"{k}: {rows_time(z, k, bw):.1f}" for k in RANKS))


if __name__ == "__main__":
    main()
