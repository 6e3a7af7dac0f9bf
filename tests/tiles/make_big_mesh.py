#!/usr/bin/env python3
"""A synthetic textured mesh of about N triangles for the tileset measurements (docs/tiles.md).

    make_big_mesh.py TRIANGLES OUT_DIR [TEXTURE_SIDE]

Writes OUT_DIR/big.ply (binary PLY: a heightfield of hills on a square grid with 1 m cells, in UTM
14N with its origin in `comment origin`, per-vertex texture coordinates, `comment TextureFile`)
and OUT_DIR/big_texture.png (TEXTURE_SIDE texels square, default 8192: a colour pattern). Needs
numpy (Debian: /usr/bin/python3 with python3-numpy).
"""
import math
import os
import struct
import sys
import zlib

import numpy as np


def write_png(path, rgb):
    h, w, _ = rgb.shape
    raw = np.zeros((h, 1 + w * 3), dtype=np.uint8)
    raw[:, 1:] = rgb.reshape(h, w * 3)
    data = zlib.compress(raw.tobytes(), 1)

    def chunk(tag, body):
        c = struct.pack(">I", len(body)) + tag + body
        return c + struct.pack(">I", zlib.crc32(tag + body) & 0xFFFFFFFF)

    with open(path, "wb") as f:
        f.write(b"\x89PNG\r\n\x1a\n")
        f.write(chunk(b"IHDR", struct.pack(">IIBBBBB", w, h, 8, 2, 0, 0, 0)))
        f.write(chunk(b"IDAT", data))
        f.write(chunk(b"IEND", b""))


def main():
    triangles = int(sys.argv[1])
    out = sys.argv[2]
    side = int(sys.argv[3]) if len(sys.argv) > 3 else 8192
    os.makedirs(out, exist_ok=True)
    n = int(math.sqrt(triangles / 2)) + 1  # vertices per side
    xs = np.arange(n, dtype=np.float64)
    x, y = np.meshgrid(xs, xs)
    z = (25 * np.sin(x / 97.0) * np.cos(y / 131.0) + 8 * np.sin((x + 2 * y) / 23.0)
         + 2 * np.cos(x / 5.3) * np.sin(y / 7.1))
    c = (n - 1) / 2.0
    verts = np.empty((n * n,), dtype=[("x", "<f4"), ("y", "<f4"), ("z", "<f4"),
                                      ("s", "<f4"), ("t", "<f4")])
    verts["x"] = (x - c).ravel()
    verts["y"] = (y - c).ravel()
    verts["z"] = z.ravel()
    verts["s"] = (x / (n - 1)).ravel()
    verts["t"] = (y / (n - 1)).ravel()
    i = np.arange(n - 1)
    a = (i[None, :] + n * i[:, None]).ravel().astype(np.uint32)
    faces = np.empty((2 * a.size,), dtype=[("n", "u1"), ("v", "<u4", (3,))])
    faces["n"] = 3
    faces["v"][0::2] = np.stack([a, a + 1, a + n + 1], axis=1)
    faces["v"][1::2] = np.stack([a, a + n + 1, a + n], axis=1)
    header = ("ply\nformat binary_little_endian 1.0\n"
              "comment origin 590000 3680000 300\ncomment crs EPSG:32614\n"
              "comment TextureFile big_texture.png\n"
              f"element vertex {n * n}\nproperty float x\nproperty float y\nproperty float z\n"
              "property float s\nproperty float t\n"
              f"element face {faces.size}\nproperty list uchar uint vertex_indices\nend_header\n")
    with open(os.path.join(out, "big.ply"), "wb") as f:
        f.write(header.encode())
        f.write(verts.tobytes())
        f.write(faces.tobytes())
    u = np.linspace(0, 1, side, dtype=np.float32)
    uu, vv = np.meshgrid(u, u)
    rgb = np.empty((side, side, 3), dtype=np.uint8)
    rgb[..., 0] = (128 + 100 * np.sin(uu * 40)).astype(np.uint8)
    rgb[..., 1] = (128 + 100 * np.cos(vv * 33)).astype(np.uint8)
    rgb[..., 2] = ((uu * 255 + vv * 255) / 2).astype(np.uint8)
    write_png(os.path.join(out, "big_texture.png"), rgb)
    print(f"{faces.size} triangles, {n * n} vertices, texture {side} x {side}")


if __name__ == "__main__":
    main()
