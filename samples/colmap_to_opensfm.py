#!/usr/bin/env python3
# samples/helicopter_survey/odm/opensfm/reconstruction.json from the COLMAP text model of the same
# survey (samples/README.md):
#   python3 samples/colmap_to_opensfm.py samples/helicopter_survey/colmap \
#       samples/helicopter_survey/odm/opensfm/reconstruction.json 36.58958333333333 -84.24583333333334 236
# The COLMAP model is in the DEM's local east-north-up frame; the reference_lla given is that
# frame's tangent point, so the OpenSfM shots are the same cameras in the same topocentric frame.
import json, math, sys
colmap, out, lat0, lon0, h0 = sys.argv[1], sys.argv[2], float(sys.argv[3]), float(sys.argv[4]), float(sys.argv[5])
cams = {}
for l in open(colmap + '/cameras.txt'):
    if l.startswith('#') or not l.strip(): continue
    f = l.split(); cid, model, w, h = f[0], f[1], int(f[2]), int(f[3]); p = list(map(float, f[4:]))
    assert model == 'PINHOLE'
    s = max(w, h)
    cams[cid] = {"projection_type": "brown", "width": w, "height": h, "focal_x": p[0] / s,
                 "focal_y": p[1] / s, "c_x": (p[2] - w / 2) / s, "c_y": (p[3] - h / 2) / s,
                 "k1": 0, "k2": 0, "k3": 0, "p1": 0, "p2": 0}
shots = {}
lines = [l for l in open(colmap + '/images.txt') if not l.startswith('#')]
for l in lines[0::2]:
    f = l.split()
    if not f: continue
    qw, qx, qy, qz = map(float, f[1:5]); t = list(map(float, f[5:8]))
    n = math.sqrt(qw*qw + qx*qx + qy*qy + qz*qz); qw, qx, qy, qz = qw/n, qx/n, qy/n, qz/n
    if qw < 0: qw, qx, qy, qz = -qw, -qx, -qy, -qz
    angle = 2 * math.atan2(math.sqrt(qx*qx + qy*qy + qz*qz), qw)
    sv = math.sqrt(qx*qx + qy*qy + qz*qz)
    r = [qx / sv * angle, qy / sv * angle, qz / sv * angle] if sv > 0 else [0, 0, 0]
    shots[f[9]] = {"camera": f[8], "rotation": r, "translation": t}
json.dump([{"cameras": cams, "shots": shots, "points": {},
            "reference_lla": {"latitude": lat0, "longitude": lon0, "altitude": h0}}],
          open(out, 'w'), indent=1)
