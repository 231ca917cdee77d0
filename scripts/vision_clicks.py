# vision_clicks.py CAL.yaml TRUTH.h5 SIGMA SEED OUT: a clicks file for `soty-record calibrate
# --clicks OUT` (docs/vision.md): where the exact camera of CAL.yaml (render --calibration-out)
# shows the eleven field marks, each moved by Gaussian noise of SIGMA pixels (seeded by SEED),
# then the colour samples at frame 0 of TRUTH.h5 (the ball, team 0's and team 1's patch, id 0's
# patch; not perturbed). Needs numpy and h5py (Debian's /usr/bin/python3).
import sys, re, numpy as np, h5py
cal, truth, sigma, seed, out = sys.argv[1], sys.argv[2], float(sys.argv[3]), int(sys.argv[4]), sys.argv[5]
txt = open(cal).read()
def nums(key):
    m = re.search(key + r':\s*\[([^\]]*)\]', txt, re.S); return np.array([float(v) for v in m.group(1).replace('\n', ' ').split(',')])
def num(key): return float(re.search(r'\n\s*' + key + r':\s*([-0-9.eE+]+)', txt).group(1))
fx, fy, cx, cy = num('fx'), num('fy'), num('cx'), num('cy')
d = nums('dist_coeffs'); R = nums('rotation').reshape(3, 3); t = nums('translation')
def project(p):
    q = R @ np.asarray(p) + t; x, y = q[0] / q[2], q[1] / q[2]; r2 = x * x + y * y
    k1, k2, p1, p2, k3 = d; rad = 1 + k1 * r2 + k2 * r2 * r2 + k3 * r2 ** 3
    xd = x * rad + 2 * p1 * x * y + p2 * (r2 + 2 * x * x); yd = y * rad + p1 * (r2 + 2 * y * y) + 2 * p2 * x * y
    return fx * xd + cx, fy * yd + cy
length, width, gw, corner = num('length'), num('width'), num('goal_width'), num('corner')
hx, hy, g, c = length / 2, width / 2, gw / 2, corner
marks = [(-hx, -g), (-hx, g), (hx, -g), (hx, g), (0, 0), (0, -hy), (0, hy), (-hx + c, -hy), (-hx + c, hy), (hx - c, -hy), (hx - c, hy)]
rng = np.random.default_rng(seed)
f = h5py.File(truth, 'r'); rob = f['robots'][0]; team = f['robot_team'][:]; rid = f['robot_id'][:]; ball = f['ball'][0]
lines = []
for m in marks:
    u, v = project([m[0], m[1], 0.0]); e = rng.normal(0, sigma, 2) if sigma > 0 else (0, 0)
    lines.append(f"{u + e[0]:.3f} {v + e[1]:.3f}")
def patch(k, off):
    x, y, h = rob[k]; cs, sn = np.cos(h), np.sin(h)
    return project([x + cs * off[0] - sn * off[1], y + sn * off[0] + cs * off[1], 0.075])
k0 = [i for i in range(len(team)) if team[i] == 0 and rid[i] == 0][0]; k1 = [i for i in range(len(team)) if team[i] == 1 and rid[i] == 0][0]
for p in [project([ball[0], ball[1], 0.02135]), patch(k0, (-0.018, 0.018)), patch(k1, (-0.018, 0.018)), patch(k0, (0.018, -0.018))]:
    lines.append(f"{p[0]:.3f} {p[1]:.3f}")
open(out, 'w').write("\n".join(lines) + "\n")
