#!/usr/bin/env python3
"""An independent reader of the terrainfo channel file (docs/bestviews.md, "The channel file"),
written from the documented format only, in pure Python. It re-derives bestviews.csv: reads every
row, checks the checksums, computes S_z, m_z, I1-I3 (docs/method.md section 4), the scaled importance
I'k and the greedy of docs/method.md section 7 (recomputed from scratch at every step), and prints the CSV.

    read_channel.py CHANNEL.tfc --score vq1 --n 10 --criterion quality:0.5 --coverage 0.9
"""
import argparse
import json
import math
import struct
import sys
import zlib


def varint(buf, pos):
    value, shift = 0, 0
    while True:
        b = buf[pos]
        pos += 1
        value |= (b & 0x7F) << shift
        if not b & 0x80:
            return value, pos
        shift += 7


def read_channel(path):
    data = open(path, "rb").read()
    if data[:8] != b"TFCHANNL":
        raise ValueError("not a channel file")
    version, nz, nv, fingerprint, meta_len = struct.unpack_from("<IQQQI", data, 8)
    if version != 1:
        raise ValueError("version %d" % version)
    pos = 8 + 4 + 24 + 4
    meta = json.loads(data[pos:pos + meta_len].decode("utf-8"))
    pos += meta_len
    (crc,) = struct.unpack_from("<I", data, pos)
    if zlib.crc32(data[:pos]) != crc:
        raise ValueError("header checksum")
    pos += 4
    rows = []
    for v in range(nv):
        start = pos
        count, pos = varint(data, pos)
        encoding = data[pos]
        total, unit = struct.unpack_from("<dd", data, pos + 1)
        pos += 17
        payload, pos = varint(data, pos)
        body = pos
        pos += payload
        (crc,) = struct.unpack_from("<I", data, pos)
        if zlib.crc32(data[start:pos]) != crc:
            raise ValueError("row %d checksum" % v)
        pos += 4
        ids, areas, prev, p = [], [], 0, body
        for _ in range(count):
            zz, p = varint(data, p)
            prev += (zz >> 1) ^ -(zz & 1)
            ids.append(prev)
        for _ in range(count):
            if encoding == 0:
                k, p = varint(data, p)
                areas.append(k * unit)
            elif encoding == 1:
                areas.append(struct.unpack_from("<f", data, p)[0])
                p += 4
            elif encoding == 3:  # u16 area code: 6-bit exponent e - (-31), 10-bit mantissa m
                (code,) = struct.unpack_from("<H", data, p)
                areas.append(math.ldexp(1.0 + (code & 0x3FF) / 1024.0, (code >> 10) - 31))
                p += 2
            elif encoding == 2:
                areas.append(struct.unpack_from("<d", data, p)[0])
                p += 8
            else:
                raise ValueError("row %d encoding %d" % (v, encoding))
        if p != body + payload:
            raise ValueError("row %d length" % v)
        rows.append((ids, areas, total))
    if data[pos:pos + 8] != b"TFCHEND.":
        raise ValueError("footer")
    (nonzeros,) = struct.unpack_from("<Q", data, pos + 8)
    (crc,) = struct.unpack_from("<I", data, pos + 16)
    if zlib.crc32(data[pos:pos + 16]) != crc or nonzeros != sum(len(r[0]) for r in rows):
        raise ValueError("footer checksum")
    return nz, meta, rows


def importance(nz, rows, score):
    """I'k per triangle: docs/method.md sections 4-5 (bits), min-max scaled over seen triangles."""
    A = sum(t for _, _, t in rows)
    S, L, P, Q = [0.0] * nz, [0.0] * nz, [0.0] * nz, [0.0] * nz
    pv, hzv = [], []
    for ids, areas, t in rows:
        h = 0.0
        if t > 0:
            for a in areas:
                h -= (a / t) * math.log2(a / t)
        pv.append(t / A)
        hzv.append(h)
        for z, a in zip(ids, areas):
            S[z] += a
            L[z] += a * math.log2(a)
            P[z] += a * math.log2(t)
            Q[z] += a * h
    hv = -sum(p * math.log2(p) for p in pv if p > 0)
    hz = -sum((s / A) * math.log2(s / A) for s in S if s > 0)
    field = [None] * nz
    for z in range(nz):
        if S[z] <= 0:
            continue
        if score == "vq1":
            field[z] = (L[z] - P[z]) / S[z] - math.log2(S[z]) + math.log2(A)
        elif score == "vq2":
            field[z] = hv - math.log2(S[z]) + L[z] / S[z]
        else:
            field[z] = hz - Q[z] / S[z]
    seen = [f for f in field if f is not None]
    lo, hi = min(seen), max(seen)
    inv = 1.0 / (hi - lo) if hi > lo else 0.0
    out = [0.0] * nz
    for z in range(nz):
        if field[z] is not None:
            s = (field[z] - lo) * inv
            out[z] = 1.0 - s if score == "vq3" else s
    return S, out


def best_views(nz, rows, score, n, criterion, target):
    S, imp = importance(nz, rows, score)
    m = [0.0] * nz
    for ids, areas, _ in rows:
        for z, a in zip(ids, areas):
            m[z] = max(m[z], a)
    tau = None if criterion == "any" else float(criterion.split(":")[1]) if ":" in criterion else 0.5
    den = sum(x for x in m if x > 0)
    covered = [False] * nz
    used = [False] * len(rows)

    def coverage():
        num = 0.0
        for z in range(nz):
            if m[z] > 0 and covered[z]:
                num += m[z]
        return num / den if den > 0 else 0.0

    steps, cumulative = [], 0.0
    while len(steps) < n and coverage() < target:
        scores = {}
        for v, (ids, areas, _) in enumerate(rows):
            if used[v]:
                continue
            open_ = [(z, a) for z, a in zip(ids, areas) if not covered[z]]
            if open_:
                s = 0.0
                for z, a in open_:
                    s += a / S[z] * imp[z]
                scores[v] = s
        if not scores:
            break
        best = max(scores.values())
        floor = best - 1e-12 * max(abs(best), 1e-300)
        pick = min(v for v, s in scores.items() if s >= floor)
        used[pick] = True
        gain = scores[pick]
        for z, a in zip(rows[pick][0], rows[pick][1]):
            if tau is None or a / m[z] > tau:
                covered[z] = True
        cumulative += gain
        steps.append((pick, gain, cumulative, coverage()))
    return steps


def csv_number(x):
    """A number field as terrainfo writes it: 17 significant digits, empty when undefined."""
    return "%.17g" % x if math.isfinite(x) else ""


def main():
    ap = argparse.ArgumentParser(description=__doc__)
    ap.add_argument("channel")
    ap.add_argument("--score", default="vq1")
    ap.add_argument("--n", type=int, default=10)
    ap.add_argument("--criterion", default="quality:0.5")
    ap.add_argument("--coverage", type=float, default=0.9)
    a = ap.parse_args()
    nz, meta, rows = read_channel(a.channel)
    names = [c["name"] for c in meta["cameras"]]
    print("rank,view,name,gain,cumulative_gain,coverage")
    for r, (v, g, c, cov) in enumerate(best_views(nz, rows, a.score, a.n, a.criterion, a.coverage)):
        print("%d,%d,%s,%s,%s,%s" % (r + 1, v, names[v], csv_number(g), csv_number(c),
                                     csv_number(cov)))


if __name__ == "__main__":
    sys.exit(main())
