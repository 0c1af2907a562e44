#!/usr/bin/python3
"""A phone-style capture of a real 3DGS scene, written as a COLMAP binary model.

What it is (nothing here is a real photograph): a real trained scene (default
../shared/data/ply/guitar.compressed.ply, PlayCanvas compressed PLY, converted with
`cinesplat-cli convert`) standing on a procedural room (floor and three walls of flat Gaussians with
a tile / plaster texture, so that held-out views see background the photos barely cover), photographed
by a hand-held walk around it:

- trajectory: 200 degrees of arc around the object at 2.0-2.6x its radius, eye height and distance
  wandering smoothly (low-frequency noise), a hand tremor of ~1% of the radius, the aim point
  jittering, roll up to ~3 degrees; --frames views, in walking order;
- lens: COLMAP OPENCV (fx = fy, barrel k1 -0.09, k2 0.015, decentring p1 4e-4, p2 -3e-4): each photo
  is rendered as a pinhole image by `cinesplat-cli render --cpu` with a margin wide enough, then
  distorted by solving the inverse of the forward model per output pixel (Newton, converged to 1e-10)
  and sampling the pinhole render bilinearly;
- photometry: per-image exposure 2^N(0, 0.15) EV and white balance N(1, 2%) per channel applied in
  linear light, sensor noise sigma 1.2/255, JPEG quality 88;
- sparse model: --points points drawn from the scene's Gaussian centres (opacity > 0.5), jittered by
  0.3% of the radius, coloured by their DC colour, with empty tracks (a stand-in for SfM; the poses
  are the exact ones that rendered the photos).

  /usr/bin/python3 scripts/make_phone_capture.py --out /tmp/phone_guitar [--scene PLY] [--frames 40] [--size 1008x756]
      [--points 4000] [--seed 7] [--cli build/app/cinesplat-cli]

Writes OUT/images/IMG_0001.jpg..., OUT/sparse/0/{cameras,images,points3D}.bin, OUT/capture.json
(every parameter drawn, per image). Large: made on demand, never committed.
"""
import argparse, json, math, os, struct, subprocess, sys
import numpy as np
from PIL import Image

ap = argparse.ArgumentParser()
root = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
ap.add_argument("--out", required=True)
ap.add_argument("--scene", default=os.path.join(root, "..", "shared", "data", "ply", "guitar.compressed.ply"))
ap.add_argument("--frames", type=int, default=40)
ap.add_argument("--size", default="1008x756")
ap.add_argument("--points", type=int, default=4000)
ap.add_argument("--seed", type=int, default=7)
ap.add_argument("--cli", default=os.path.join(root, "build", "app", "cinesplat-cli"))
args = ap.parse_args()
W, H = map(int, args.size.split("x"))
rng = np.random.default_rng(args.seed)
os.makedirs(os.path.join(args.out, "images"), exist_ok=True)
os.makedirs(os.path.join(args.out, "sparse", "0"), exist_ok=True)
work = os.path.join(args.out, "work")
os.makedirs(work, exist_ok=True)

# --- The scene: the real splats (converted to the standard layout) ------------------------------
plain = os.path.join(work, "object.ply")
if not os.path.exists(plain):
    subprocess.run([args.cli, "convert", args.scene, plain], check=True)


def read_ply(path):
    with open(path, "rb") as f:
        names, n = [], 0
        while True:
            line = f.readline().decode().strip()
            if line.startswith("element vertex"):
                n = int(line.split()[2])
            elif line.startswith("property"):
                assert line.split()[1] == "float", line
                names.append(line.split()[2])
            elif line == "end_header":
                break
        data = np.frombuffer(f.read(n * 4 * len(names)), dtype="<f4").reshape(n, len(names))
    return names, data.copy()


names, obj = read_ply(plain)
col = {k: i for i, k in enumerate(names)}
xyz = obj[:, [col["x"], col["y"], col["z"]]]
opacity = 1 / (1 + np.exp(-obj[:, col["opacity"]]))
solid = xyz[opacity > 0.5]
lo, hi = np.percentile(solid, 2, axis=0), np.percentile(solid, 98, axis=0)
centre = 0.5 * (lo + hi)
# Up: the axis the object is tallest along is taken as vertical (the guitar stands upright); its sign
# from the scene's convention (3DGS captures are usually y-down).
up_axis = int(np.argmax(hi - lo))
up = np.zeros(3); up[up_axis] = -1.0 if up_axis == 1 else 1.0
radius = 0.5 * float(np.linalg.norm(hi - lo))
floor_h = float(np.dot(up, lo if up[up_axis] > 0 else hi)) - 0.02 * radius  # just below the object's foot


def basis(n):
    a = np.array([1.0, 0, 0]) if abs(n[0]) < 0.9 else np.array([0, 1.0, 0])
    u = np.cross(n, a); u /= np.linalg.norm(u)
    return u, np.cross(n, u)


def quat_from_matrix(R):  # rotation matrix -> (w, x, y, z)
    t = np.trace(R)
    if t > 0:
        s = math.sqrt(t + 1.0) * 2
        return np.array([0.25 * s, (R[2, 1] - R[1, 2]) / s, (R[0, 2] - R[2, 0]) / s, (R[1, 0] - R[0, 1]) / s])
    i = int(np.argmax(np.diag(R)))
    j, k = (i + 1) % 3, (i + 2) % 3
    s = math.sqrt(1.0 + R[i, i] - R[j, j] - R[k, k]) * 2
    q = np.zeros(4)
    q[0] = (R[k, j] - R[j, k]) / s
    q[1 + i] = 0.25 * s
    q[1 + j] = (R[j, i] + R[i, j]) / s
    q[1 + k] = (R[k, i] + R[i, k]) / s
    return q


def plane(origin, e1, e2, size1, size2, spacing, texture):
    """Flat Gaussians on a grid over origin + a e1 + b e2, a in [0,size1], b in [0,size2]."""
    a = np.arange(0, size1, spacing) + 0.5 * spacing
    b = np.arange(0, size2, spacing) + 0.5 * spacing
    A, B = np.meshgrid(a, b)
    A, B = A.ravel(), B.ravel()
    p = origin[None] + A[:, None] * e1[None] + B[:, None] * e2[None]
    rgb = texture(A, B)
    n = np.cross(e1, e2)
    q = quat_from_matrix(np.stack([e1, e2, n], axis=1))
    rows = np.zeros((len(A), len(names)), dtype=np.float32)
    rows[:, [col["x"], col["y"], col["z"]]] = p
    for c in range(3):
        rows[:, col["f_dc_%d" % c]] = (rgb[:, c] - 0.5) / 0.28209479177387814
    rows[:, col["opacity"]] = 6.0
    rows[:, [col["scale_0"], col["scale_1"], col["scale_2"]]] = np.log([0.75 * spacing, 0.75 * spacing, 0.02 * spacing])
    rows[:, [col["rot_0"], col["rot_1"], col["rot_2"], col["rot_3"]]] = q
    return rows


def value_noise(A, B, freq, seed):
    g = np.random.default_rng(seed).random((64, 64))
    x, y = A * freq, B * freq
    x0, y0 = np.floor(x).astype(int), np.floor(y).astype(int)
    fx, fy = x - x0, y - y0
    fx, fy = fx * fx * (3 - 2 * fx), fy * fy * (3 - 2 * fy)
    v = lambda i, j: g[i % 64, j % 64]
    return (v(x0, y0) * (1 - fx) * (1 - fy) + v(x0 + 1, y0) * fx * (1 - fy) + v(x0, y0 + 1) * (1 - fx) * fy +
            v(x0 + 1, y0 + 1) * fx * fy)


def tiles(A, B):  # warm floor tiles with grout and mottling
    s = 0.5 * radius
    grout = (np.minimum(np.mod(A, s), np.mod(B, s)) < 0.05 * s)
    tone = 0.75 + 0.25 * value_noise(A, B, 4.0 / radius, 1)
    base = np.stack([0.62 * tone, 0.45 * tone, 0.33 * tone], 1)
    base[grout] = [0.25, 0.23, 0.22]
    return base


def plaster(A, B):  # pale blue-grey plaster, low-frequency stains and a darker skirting band
    t = 0.8 + 0.2 * value_noise(A, B, 3.0 / radius, 2) + 0.05 * value_noise(A, B, 12.0 / radius, 3)
    c = np.stack([0.58 * t, 0.64 * t, 0.70 * t], 1)
    c[B < 0.15 * radius] *= 0.55
    return c


e1, e2 = basis(up)
room = 6.0 * radius
spacing = radius / 22
origin = centre - up * (np.dot(centre, up) - floor_h) - 0.5 * room * (e1 + e2)
parts = [plane(origin, e1, e2, room, room, spacing, tiles)]
wall_h = 3.0 * radius
for w0, dirn in ((origin, e1), (origin + room * e1, e2), (origin + room * e2, e1)):
    parts.append(plane(w0, dirn, up, room, wall_h, spacing, plaster))
scene = np.concatenate([obj] + parts)
scene_path = os.path.join(work, "scene.ply")
with open(scene_path, "wb") as f:
    f.write(("ply\nformat binary_little_endian 1.0\nelement vertex %d\n" % len(scene)).encode())
    for k in names:
        f.write(("property float %s\n" % k).encode())
    f.write(b"end_header\n")
    f.write(scene.astype("<f4").tobytes())

# --- The hand-held walk ---------------------------------------------------------------------------
n = args.frames


def smooth_noise(count, knots, amp):
    k = rng.normal(0, amp, knots)
    return np.interp(np.linspace(0, knots - 1, count), np.arange(knots), k)


arc = np.radians(np.linspace(0, 200, n)) + rng.uniform(0, 2 * math.pi)
dist = radius * (2.3 + smooth_noise(n, 6, 0.15))
height = radius * (0.55 + smooth_noise(n, 6, 0.2))
focal = 0.85 * W  # a phone's main camera: ~61 degrees horizontal field of view
K = dict(fx=focal, fy=focal, cx=W / 2, cy=H / 2, k1=-0.09, k2=0.015, p1=4e-4, p2=-3e-4)
margin = 1.25  # the pinhole render covers what the barrel lens sees (checked below)
RW, RH = int(W * margin) // 2 * 2, int(H * margin) // 2 * 2
frames, cams = [], []
for i in range(n):
    eye = (centre + dist[i] * (math.cos(arc[i]) * e1 + math.sin(arc[i]) * e2) + up * height[i] +
           rng.normal(0, 0.01 * radius, 3))
    target = centre + rng.normal(0, 0.05 * radius, 3) - 0.1 * radius * up
    fwd = target - eye; fwd /= np.linalg.norm(fwd)
    right = np.cross(fwd, up); right /= np.linalg.norm(right)
    down = np.cross(fwd, right)
    roll = math.radians(rng.normal(0, 1.5))
    r2 = math.cos(roll) * right + math.sin(roll) * down
    d2 = -math.sin(roll) * right + math.cos(roll) * down
    R_wc = np.stack([r2, d2, fwd])  # world -> camera (OpenCV axes)
    t_wc = -R_wc @ eye
    c2w_gl = np.eye(4)
    c2w_gl[:3, 0], c2w_gl[:3, 1], c2w_gl[:3, 2], c2w_gl[:3, 3] = r2, -d2, -fwd, eye
    frames.append({"file_path": "r%03d" % i, "w": RW, "h": RH, "fl_x": focal, "fl_y": focal, "cx": RW / 2,
                   "cy": RH / 2, "transform_matrix": c2w_gl.tolist()})
    cams.append((R_wc, t_wc))
render_json = os.path.join(work, "render_transforms.json")
json.dump({"frames": frames}, open(render_json, "w"))

# Undistorted normalised coordinates of every output pixel centre (inverse of the forward model).
u, v = np.meshgrid(np.arange(W) + 0.5, np.arange(H) + 0.5)
xd, yd = (u - K["cx"]) / K["fx"], (v - K["cy"]) / K["fy"]


def distort(x, y):
    r2 = x * x + y * y
    rad = 1 + K["k1"] * r2 + K["k2"] * r2 * r2
    return (x * rad + 2 * K["p1"] * x * y + K["p2"] * (r2 + 2 * x * x),
            y * rad + K["p1"] * (r2 + 2 * y * y) + 2 * K["p2"] * x * y)


x, y = xd.copy(), yd.copy()
for it in range(50):  # Newton with a numerical Jacobian
    fx_, fy_ = distort(x, y)
    ex, ey = fx_ - xd, fy_ - yd
    if max(np.abs(ex).max(), np.abs(ey).max()) < 1e-10:
        break
    h = 1e-7
    ax, ay = distort(x + h, y); bx, by = distort(x, y + h)
    j11, j21, j12, j22 = (ax - fx_) / h, (ay - fy_) / h, (bx - fx_) / h, (by - fy_) / h
    det = j11 * j22 - j12 * j21
    x -= (j22 * ex - j12 * ey) / det
    y -= (-j21 * ex + j11 * ey) / det
else:
    sys.exit("make_phone_capture: the inverse distortion did not converge")
su, sv = focal * x + RW / 2 - 0.5, focal * y + RH / 2 - 0.5  # pixel-index coordinates in the render
assert su.min() >= 0 and sv.min() >= 0 and su.max() <= RW - 1 and sv.max() <= RH - 1, "margin too small"
i0, j0 = np.floor(su).astype(int), np.floor(sv).astype(int)
i0, j0 = np.minimum(i0, RW - 2), np.minimum(j0, RH - 2)
wu, wv = (su - i0)[..., None], (sv - j0)[..., None]

srgb_to_lin = lambda c: np.where(c <= 0.04045, c / 12.92, ((c + 0.055) / 1.055) ** 2.4)
lin_to_srgb = lambda c: np.where(c <= 0.0031308, 12.92 * c, 1.055 * np.power(np.maximum(c, 0), 1 / 2.4) - 0.055)
per_image = []
for i in range(n):
    png = os.path.join(work, "r%03d.png" % i)
    if not os.path.exists(png):
        subprocess.run([args.cli, "render", scene_path, "--transforms", render_json, "--frame", str(i), "--cpu",
                        "--background", "0.5,0.5,0.5", "--out", png], check=True, stdout=subprocess.DEVNULL)
    img = np.asarray(Image.open(png).convert("RGB"), dtype=np.float64) / 255
    out = (img[j0, i0] * (1 - wu) * (1 - wv) + img[j0, i0 + 1] * wu * (1 - wv) + img[j0 + 1, i0] * (1 - wu) * wv +
           img[j0 + 1, i0 + 1] * wu * wv)
    ev = float(np.clip(rng.normal(0, 0.15), -0.4, 0.4))
    wb = np.clip(rng.normal(1, 0.02, 3), 0.95, 1.05)
    out = lin_to_srgb(np.clip(srgb_to_lin(out) * (2 ** ev) * wb, 0, 1))
    out = np.clip(out + rng.normal(0, 1.2 / 255, out.shape), 0, 1)
    name = "IMG_%04d.jpg" % (i + 1)
    Image.fromarray((out * 255 + 0.5).astype(np.uint8)).save(os.path.join(args.out, "images", name), quality=88)
    per_image.append({"name": name, "exposure_ev": ev, "white_balance": wb.tolist()})

# --- COLMAP binary model ---------------------------------------------------------------------------
sp = os.path.join(args.out, "sparse", "0")
with open(os.path.join(sp, "cameras.bin"), "wb") as f:
    f.write(struct.pack("<Q", 1))
    f.write(struct.pack("<iiQQ", 1, 4, W, H))  # model 4 = OPENCV
    f.write(struct.pack("<8d", K["fx"], K["fy"], K["cx"], K["cy"], K["k1"], K["k2"], K["p1"], K["p2"]))
with open(os.path.join(sp, "images.bin"), "wb") as f:
    f.write(struct.pack("<Q", n))
    for i, (R_wc, t_wc) in enumerate(cams):
        q = quat_from_matrix(R_wc)
        f.write(struct.pack("<I4d3dI", i + 1, *q, *t_wc, 1))
        f.write(per_image[i]["name"].encode() + b"\0")
        f.write(struct.pack("<Q", 0))
keep = np.flatnonzero(opacity[: len(obj)] > 0.5)
obj_pick = rng.choice(keep, size=min(len(keep), args.points * 3 // 4), replace=False)
bg = np.concatenate(parts)
pick = rng.choice(len(bg), size=args.points - len(obj_pick), replace=False)
dc_rows = np.concatenate([obj[obj_pick], bg[pick]])
pts = dc_rows[:, [col["x"], col["y"], col["z"]]] + rng.normal(0, 0.003 * radius, (args.points, 3))
dc = np.clip(0.5 + 0.28209479177387814 * dc_rows[:, [col["f_dc_0"], col["f_dc_1"], col["f_dc_2"]]], 0, 1)
with open(os.path.join(sp, "points3D.bin"), "wb") as f:
    f.write(struct.pack("<Q", len(pts)))
    for k, (p, c) in enumerate(zip(pts, dc)):
        f.write(struct.pack("<Q3d3Bd", k + 1, *p, *(int(round(255 * x)) for x in c), 0.0))
        f.write(struct.pack("<Q", 0))
json.dump({"scene": os.path.abspath(args.scene), "object_gaussians": len(obj), "room_gaussians": len(bg),
           "up": up.tolist(), "radius": radius, "camera": dict(model="OPENCV", width=W, height=H, **K),
           "frames": n, "arc_degrees": 200, "jpeg_quality": 88, "noise_sigma": 1.2 / 255,
           "points": int(args.points), "images": per_image, "seed": args.seed},
          open(os.path.join(args.out, "capture.json"), "w"), indent=1)
print("make_phone_capture: %d photos %dx%d OPENCV, %d sparse points, scene %d + %d room Gaussians -> %s" %
      (n, W, H, len(pts), len(obj), len(bg), args.out))
