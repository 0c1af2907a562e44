#!/usr/bin/env python3
"""Regenerates the fuzzers' seed corpora in tests/fuzz/corpus/<target>/ (small files, committed):
hand-made files covering each format's variants, and the heads of the real files in ../shared/data
(cut to a few rows and their headers fixed) when it is there. Run from anywhere:
    python3 tests/fuzz/make_corpus.py"""
import json
import os
import shutil
import struct
import subprocess
import zlib

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(os.path.dirname(HERE))
SHARED = os.path.join(os.path.dirname(ROOT), "shared", "data")
SEP = b"\n~~CINEFUZZ~~\n"  # fuzz_input.h: kSeparator
PROPS = ["x", "y", "z", "f_dc_0", "f_dc_1", "f_dc_2", "opacity", "scale_0", "scale_1", "scale_2",
         "rot_0", "rot_1", "rot_2", "rot_3"]


def write(target, name, data):
    d = os.path.join(HERE, "corpus", target)
    os.makedirs(d, exist_ok=True)
    with open(os.path.join(d, name), "wb") as f:
        f.write(data if isinstance(data, bytes) else data.encode())


def row(i, rest=0):
    return [0.1 * i, 0.2, -0.3, 0.5, 0.1, -0.2] + [0.01 * k for k in range(rest)] + \
           [1.5, -3.0, -2.5, -2.0, 0.9, 0.1, 0.2, 0.3]


def ply(fmt, n, rest=0, extra_props="", extra_elements=""):
    props = PROPS[:6] + [f"f_rest_{k}" for k in range(rest)] + PROPS[6:]
    head = f"ply\nformat {fmt} 1.0\ncomment seed\n{extra_elements}element vertex {n}\n"
    head += "".join(f"property float {p}\n" for p in props) + extra_props + "end_header\n"
    rows = [row(i, rest) for i in range(n)]
    if fmt == "ascii":
        body = "".join(" ".join(repr(v) for v in r) + "\n" for r in rows).encode()
    else:
        e = "<" if fmt == "binary_little_endian" else ">"
        body = b"".join(struct.pack(e + f"{len(r)}f", *r) for r in rows)
    return head.encode() + body


def ply_seeds():
    for fmt in ("ascii", "binary_little_endian", "binary_big_endian"):
        write("ply", f"{fmt}_sh0.ply", ply(fmt, 3))
        write("ply", f"{fmt}_sh1.ply", ply(fmt, 2, rest=9))
    write("ply", "sh3.ply", ply("binary_little_endian", 1, rest=45))
    # A face element (a list) before the vertices, and vertex properties that are not 3DGS ones.
    head = "ply\nformat ascii 1.0\nelement face 1\nproperty list uchar int vertex_indices\nelement vertex 2\n"
    head += "".join(f"property float {p}\n" for p in PROPS) + "property float nx\nproperty uchar red\nend_header\n"
    body = "3 0 1 2\n" + "".join(" ".join(repr(v) for v in row(i)) + " 0.0 7\n" for i in range(2))
    write("ply", "normals_and_face.ply", head + body)
    write("ply", "doubles_ints.ply",
          b"ply\nformat binary_little_endian 1.0\nelement vertex 1\n" +
          b"".join(f"property {'double' if i < 3 else 'float'} {p}\n".encode() for i, p in enumerate(PROPS)) +
          b"property short extra\nend_header\n" + struct.pack("<3d11fh", *row(0), 7))
    # Compressed (PlayCanvas/SuperSplat): one chunk, 3 splats, with and without an sh element.
    chunk_props = ["min_x", "min_y", "min_z", "max_x", "max_y", "max_z", "min_scale_x", "min_scale_y",
                   "min_scale_z", "max_scale_x", "max_scale_y", "max_scale_z", "min_r", "min_g", "min_b",
                   "max_r", "max_g", "max_b"]
    for sh in (False, True):
        head = "ply\nformat binary_little_endian 1.0\nelement chunk 1\n"
        head += "".join(f"property float {p}\n" for p in chunk_props)
        head += "element vertex 3\n" + "".join(f"property uint packed_{p}\n" for p in ("position", "rotation", "scale", "color"))
        if sh:
            head += "element sh 3\n" + "".join(f"property uchar f_rest_{k}\n" for k in range(9))
        head += "end_header\n"
        body = struct.pack("<18f", -1, -1, -1, 1, 1, 1, -5, -5, -5, -1, -1, -1, 0, 0, 0, 1, 1, 1)
        for i in range(3):
            body += struct.pack("<4I", 0x12345678 * (i + 1) & 0xFFFFFFFF, 0x40000000 | (0x2AA << 10) | i,
                                0x55555555, 0xFF8040C0 - i)
        if sh:
            body += bytes(range(27))
        write("ply", f"compressed{'_sh1' if sh else ''}.ply", head.encode() + body)
    real = os.path.join(SHARED, "ply", "guitar.compressed.ply")
    if os.path.exists(real):  # its header, one chunk and the first 300 splats (two chunks' worth)
        d = open(real, "rb").read()
        end = d.index(b"end_header\n") + 11
        head = d[:end].decode().replace("element chunk 355", "element chunk 2").replace("element vertex 90854", "element vertex 300")
        body = d[end:end + 2 * 72] + d[end + 355 * 72:end + 355 * 72 + 300 * 16]
        write("ply", "guitar_head.compressed.ply", head.encode() + body)
    real = os.path.join(SHARED, "ply", "train-1000.ply")
    if os.path.exists(real):
        d = open(real, "rb").read()
        end = d.index(b"end_header\n") + 11
        head = d[:end].decode()
        n = int(head.split("element vertex ")[1].split("\n")[0])
        rec = (len(d) - end) // n
        write("ply", "train_head.ply", head.replace(f"element vertex {n}", "element vertex 2").encode() + d[end:end + 2 * rec])


def splat_seeds():
    def rec(i):
        return struct.pack("<6f", 0.1 * i, 0.2, 0.3, 0.05, 0.06, 0.07) + bytes([200, 100, 50, 255, 255, 128, 128, 128])
    write("splat", "three.splat", rec(0) + rec(1) + rec(2))
    write("splat", "one.splat", rec(5))
    write("splat", "empty.splat", b"")


def spz_seeds():
    """.spz: inflated streams (the fuzz target gzips what is not gzip already, so mutations reach the
    decoder) and real gzip files: versions 2 and 3, SH degrees 0, 1, 3, 4, the extensions flag, and
    the first splats of splat-transform's file of train-1000 (tests/data/spz)."""
    def head(version, n, degree, flags=0):
        return struct.pack("<IIIBBBB", 0x5053474E, version, n, degree, 12, flags, 0)

    def body(n, version, degree):
        dim = {0: 0, 1: 3, 2: 8, 3: 15, 4: 24}[degree]
        pos = b"".join(struct.pack("<i", (i * 1000 - 2000) & 0xFFFFFF)[:3] * 3 for i in range(n))
        rot = bytes([0x40, 0x00, 0x20, 0x40] if version >= 3 else [0x90, 0x70, 0x80]) * n
        return pos + bytes([200] * n) + bytes([120, 130, 140] * n) + bytes([100, 90, 80] * n) + rot + \
            bytes((128 + 16 * k) & 0xFF for k in range(3 * dim)) * n

    def gz(raw):
        c = zlib.compressobj(9, zlib.DEFLATED, 31)
        return c.compress(raw) + c.flush()

    write("spz", "v3_sh0.raw", head(3, 3, 0) + body(3, 3, 0))
    write("spz", "v3_sh1.raw", head(3, 2, 1) + body(2, 3, 1))
    write("spz", "v2_sh1.raw", head(2, 2, 1) + body(2, 2, 1))
    write("spz", "v3_sh3.raw", head(3, 1, 3) + body(1, 3, 3))
    write("spz", "v3_sh4.raw", head(3, 1, 4) + body(1, 3, 4))
    write("spz", "v3_extensions.raw", head(3, 1, 0, flags=3) + body(1, 3, 0) + b"\x01\x00\x00\x00" * 4)
    write("spz", "v3_sh1.spz", gz(head(3, 2, 1) + body(2, 3, 1)))
    write("spz", "v2_sh0.spz", gz(head(2, 3, 0) + body(3, 2, 0)))
    real = os.path.join(ROOT, "tests", "data", "spz", "train-1000.splat-transform-v3.spz")
    if os.path.exists(real):  # its first 4 splats, each attribute cut to them
        raw = zlib.decompress(open(real, "rb").read(), 31)
        _, version, n, degree, bits, flags, _ = struct.unpack("<IIIBBBB", raw[:16])
        dim = {0: 0, 1: 3, 2: 8, 3: 15, 4: 24}[degree]
        sizes = [9, 1, 3, 3, 4 if version >= 3 else 3, 3 * dim]
        at, parts, k = 16, [], 4
        for size in sizes:
            parts.append(raw[at:at + k * size])
            at += n * size
        cut = struct.pack("<IIIBBBB", 0x5053474E, version, k, degree, bits, flags, 0) + b"".join(parts)
        write("spz", "train_head.spz", gz(cut))
    # Version 4: the same sections as zstd streams behind the plain 32-byte header and its table
    # (the `zstd` program compresses; without it these seeds are left as they are).
    if shutil.which("zstd"):
        def zst(raw):
            return subprocess.run(["zstd", "-q", "-c", "-3"], input=raw, stdout=subprocess.PIPE, check=True).stdout

        def v4(n, degree, flags=0, zone=b""):
            dim = {0: 0, 1: 3, 2: 8, 3: 15, 4: 24}[degree]
            raw = body(n, 3, degree)
            sections, at = [], 0
            for size in [9, 1, 3, 3, 4, 3 * dim]:
                if size:
                    sections.append(raw[at:at + n * size])
                at += n * size
            streams = [zst(x) for x in sections]
            header = struct.pack("<IIIBBBBI", 0x5053474E, 4, n, degree, 12, flags, len(streams), 32 + len(zone)) + bytes(12)
            table = b"".join(struct.pack("<QQ", len(z), len(x)) for z, x in zip(streams, sections))
            return header + zone + table + b"".join(streams)

        write("spz", "v4_sh0.spz", v4(3, 0))
        write("spz", "v4_sh1.spz", v4(2, 1))
        write("spz", "v4_sh3.spz", v4(1, 3))
        write("spz", "v4_extensions.spz", v4(1, 0, flags=2, zone=struct.pack("<II", 0xADBE0003, 4) + struct.pack("<I", 4)))


def ksplat(level, degree, sections, bucket_size=2, partial=(1,)):
    """A .ksplat (GaussianSplats3D SplatBuffer 0.1) of len(sections) sections of the given splat
    counts; at levels 1 and 2 each section has full buckets of bucket_size, then partly filled ones
    of the lengths in `partial` (which must add up)."""
    comps = {0: 0, 1: 9, 2: 24}[degree]
    head = bytearray(4096)
    n = sum(sections)
    struct.pack_into("<BBBBIIII", head, 0, 0, 1, 0, 0, len(sections), len(sections), n, n)
    struct.pack_into("<H", head, 20, level)
    struct.pack_into("<5f", head, 24, 0, 0, 0, -1.5, 1.5)
    section_heads, bodies = b"", b""
    for count in sections:
        rest = count - sum(partial) if level else count
        full = rest // bucket_size if level else 0
        assert not level or full * bucket_size == rest
        parts = list(partial) if level else []
        buckets = full + len(parts)
        sh = bytearray(1024)
        struct.pack_into("<IIIIfHHIIIIH", sh, 0, count, count, bucket_size if level else 0, buckets,
                         5.0 if level else 0.0, 12 if level else 0, 0, 32767 if level else 0, 0, full, len(parts),
                         degree)
        body = b""
        if level:
            body += b"".join(struct.pack("<I", p) for p in parts)
            body += b"".join(struct.pack("<3f", 0.5 * b, -1.0, 2.0) for b in range(buckets))
        for i in range(count):
            if level == 0:
                body += struct.pack("<3f3f4f", 0.1 * i, 0.2, -0.3, 0.05, 0.06, 0.07, 0.9, 0.1, 0.2, 0.3)
            else:
                # float16: 0.05 = 0x2a66, 0.9 = 0x3b33, 0.1 = 0x2e66, 0.2 = 0x3266, 0.3 = 0x34cd
                body += struct.pack("<3H3H4H", 32767 + 100 * i, 32000, 33000, 0x2a66, 0x2a66, 0x2a66,
                                    0x3b33, 0x2e66, 0x3266, 0x34cd)
            body += bytes([200, 100, 50, 255 - i])
            if level == 0:
                body += struct.pack(f"<{comps}f", *[0.01 * k for k in range(comps)])
            elif level == 1:
                body += struct.pack(f"<{comps}H", *[0x2000 + 64 * k for k in range(comps)])
            else:
                body += bytes((10 * k) & 0xFF for k in range(comps))
        struct.pack_into("<I", sh, 28, len(body))
        section_heads += bytes(sh)
        bodies += body
    return bytes(head) + section_heads + bodies


def ksplat_seeds():
    """.ksplat: hand-made files at levels 0, 1, 2, SH degrees 0-2, one and two sections, full and
    partly filled buckets; and cuts of the converter's own files of train-1000 (tests/data/ksplat)."""
    write("ksplat", "l0_sh0.ksplat", ksplat(0, 0, [3]))
    write("ksplat", "l0_sh2_two_sections.ksplat", ksplat(0, 2, [2, 1]))
    write("ksplat", "l1_sh1.ksplat", ksplat(1, 1, [5], bucket_size=2, partial=(1,)))
    write("ksplat", "l1_sh0_two_sections.ksplat", ksplat(1, 0, [5, 3], bucket_size=2, partial=(1,)))
    write("ksplat", "l2_sh2.ksplat", ksplat(2, 2, [3], bucket_size=1, partial=(2,)))
    data = os.path.join(ROOT, "tests", "data", "ksplat")
    real = os.path.join(data, "train-1000.l0.sh2.ksplat")
    if os.path.exists(real):  # its first 20 splats, the counts patched
        d = bytearray(open(real, "rb").read()[:4096 + 1024 + 20 * 140])
        struct.pack_into("<II", d, 12, 20, 20)
        struct.pack_into("<II", d, 4096, 20, 20)
        struct.pack_into("<I", d, 4096 + 28, 20 * 140)
        write("ksplat", "train_head_l0.ksplat", bytes(d))
    real = os.path.join(data, "train-1000.l2.sh2.ksplat")
    if os.path.exists(real):  # its partly filled buckets only: the full ones (first in file) cut
        d = open(real, "rb").read()
        h = d[4096:5120]
        count, _, bsize, buckets = struct.unpack_from("<IIII", h, 0)
        full, parts = struct.unpack_from("<II", h, 32)
        lengths = d[5120:5120 + 4 * parts]
        centres = d[5120 + 4 * parts + 12 * full:5120 + 4 * parts + 12 * buckets]
        splats = d[5120 + 4 * parts + 12 * buckets + 48 * full * bsize:]
        n = count - full * bsize
        head = bytearray(d[:4096])
        struct.pack_into("<II", head, 12, n, n)
        sh = bytearray(h)
        struct.pack_into("<IIII", sh, 0, n, n, bsize, parts)
        struct.pack_into("<I", sh, 28, len(lengths) + len(centres) + len(splats))
        struct.pack_into("<I", sh, 32, 0)
        write("ksplat", "train_partial_buckets_l2.ksplat", bytes(head) + bytes(sh) + lengths + centres + splats)


def colmap_bin_seeds():
    cams = struct.pack("<Q", 2)
    cams += struct.pack("<IiQQ", 1, 1, 64, 48) + struct.pack("<4d", 50, 52, 32, 24)   # PINHOLE
    cams += struct.pack("<IiQQ", 2, 0, 32, 32) + struct.pack("<3d", 30, 16, 16)       # SIMPLE_PINHOLE
    ims = struct.pack("<Q", 2)
    for i in (1, 2):
        ims += struct.pack("<I4d3dI", i, 1, 0, 0, 0, 0.1 * i, 0, 2, i) + f"img{i}.png".encode() + b"\0"
        ims += struct.pack("<Q", 2) + struct.pack("<ddq", 10, 12, 1) + struct.pack("<ddq", 20, 22, -1)
    pts = struct.pack("<Q", 1) + struct.pack("<Q3d3Bd", 1, 0.1, 0.2, 1.5, 200, 100, 50, 0.7)
    pts += struct.pack("<Q", 2) + struct.pack("<II", 1, 0) + struct.pack("<II", 2, 0)
    write("colmap_bin", "two_views", cams + SEP + ims + SEP + pts)
    sparse = os.path.join(SHARED, "colmap", "house23", "sparse", "0")
    if os.path.isdir(sparse):  # the real cameras.bin, with the heads of images.bin / points3D.bin
        c = open(os.path.join(sparse, "cameras.bin"), "rb").read()
        write("colmap_bin", "house23_cameras", c + SEP + struct.pack("<Q", 0) + SEP + struct.pack("<Q", 0))


def colmap_txt_seeds():
    cams = "# Camera list\n1 PINHOLE 64 48 50 52 32 24\n2 SIMPLE_PINHOLE 32 32 30 16 16\n3 SIMPLE_RADIAL 32 32 30 16 16 0\n"
    ims = "# Image list\n1 1 0 0 0 0.1 0 2 1 img1.png\n10 12 1 20 22 -1\n2 0.7071 0 0.7071 0 0 0 2 2 img2.png\n\n"
    pts = "# 3D points\n1 0.1 0.2 1.5 200 100 50 0.7 1 0 2 0\n"
    write("colmap_txt", "two_views", (cams + SEP.decode() + ims + SEP.decode() + pts).encode())


def transforms_seeds():
    m = [[1, 0, 0, 0.1], [0, 1, 0, 0.2], [0, 0, 1, 4], [0, 0, 0, 1]]
    write("transforms", "nerf_synthetic.json", json.dumps(
        {"camera_angle_x": 0.69, "frames": [{"file_path": "./train/r_0", "rotation": 0.01, "transform_matrix": m},
                                            {"file_path": "./train/r_1", "transform_matrix": m}]}, indent=1))
    write("transforms", "instant_ngp.json", json.dumps(
        {"fl_x": 100, "fl_y": 101, "cx": 32, "cy": 24, "w": 64, "h": 48, "aabb_scale": 4,
         "frames": [{"file_path": "images/a.png", "transform_matrix": m, "w": 64, "h": 48}]}, indent=1))
    write("transforms", "angle_y.json", json.dumps(
        {"camera_angle_x": 0.7, "camera_angle_y": 0.5, "frames": [{"file_path": "in.img", "transform_matrix": m}]}))
    real = os.path.join(SHARED, "nerf_synthetic", "lego", "transforms_train.json")
    if os.path.exists(real):
        j = json.load(open(real))
        j["frames"] = j["frames"][:2]
        write("transforms", "lego_head.json", json.dumps(j, indent=1))


def project_seeds():
    src = os.path.join(ROOT, "assets", "plant.cine.json")
    write("project", "plant.cine.json", open(src, "rb").read())
    write("project", "minimal.cine.json", '{"format": "cinesplat-project", "version": 1, "scene": "s.ply"}\n')
    p = json.load(open(src))
    p["fields"] += [{"type": "spiral"}, {"type": "oscillation"}, {"type": "noise"}]
    p["posing"] = {"mode": "skinned", "sigma_voxels": 0.25}
    p["camera"] = {"mode": "manual", "eye": [1, 2, 3], "target": [0, 0, 0], "up": [0, 0, 1], "fov_y_deg": 30}
    write("project", "variants.cine.json", json.dumps(p, indent=1))


def trajectory_seeds():
    # tests/fuzz: the CINETRAJ layout of core/include/cine/project/trajectory_file.h.
    for n, frames, flags in ((2, 3, 1), (1, 1, 1), (3, 2, 0), (0, 0, 1)):  # n0_f0: empty, valid
        head = b"CINETRAJ" + struct.pack("<IIQIffI", 1, flags, n, frames, 24.0, 0.1, 0)
        body = b""
        for f in range(frames):
            body += struct.pack(f"<{3 * n}f", *[0.1 * (f + k) for k in range(3 * n)])
            if flags & 1:
                body += struct.pack(f"<{4 * n}f", *([1.0, 0.0, 0.0, 0.0] * n))
        write("trajectory", f"n{n}_f{frames}_flags{flags}.traj", head + body)


def png(w, h, channels, bits, rows):
    colour = {1: 0, 2: 4, 3: 2, 4: 6}[channels]
    raw = b"".join(b"\0" + r for r in rows)
    def chunk(t, d):
        return struct.pack(">I", len(d)) + t + d + struct.pack(">I", zlib.crc32(t + d) & 0xFFFFFFFF)
    return (b"\x89PNG\r\n\x1a\n" + chunk(b"IHDR", struct.pack(">IIBBBBB", w, h, bits, colour, 0, 0, 0)) +
            chunk(b"IDAT", zlib.compress(raw)) + chunk(b"IEND", b""))


def image_seeds():
    for c in (1, 2, 3, 4):
        write("image", f"rgba{c}_8bit.png", png(3, 2, c, 8, [bytes((17 * k) % 256 for k in range(3 * c))] * 2))
    write("image", "rgb_16bit.png", png(2, 2, 3, 16, [bytes(range(12))] * 2))
    golden = os.path.join(ROOT, "tests", "data", "golden")
    for name in sorted(os.listdir(golden)) if os.path.isdir(golden) else []:
        p = os.path.join(golden, name)
        if name.endswith(".png") and os.path.getsize(p) < 8192:
            write("image", "golden_" + name, open(p, "rb").read())
    imgs = os.path.join(SHARED, "colmap", "house23", "images")
    if os.path.isdir(imgs):  # a real JPEG's headers (decoding stops early, the markers are real)
        first = sorted(os.listdir(imgs))[0]
        write("image", "house23_head.jpg", open(os.path.join(imgs, first), "rb").read()[:4096])


def main():
    shutil.rmtree(os.path.join(HERE, "corpus"), ignore_errors=True)
    ply_seeds()
    splat_seeds()
    spz_seeds()
    ksplat_seeds()
    colmap_bin_seeds()
    colmap_txt_seeds()
    transforms_seeds()
    project_seeds()
    trajectory_seeds()
    image_seeds()


if __name__ == "__main__":
    main()
