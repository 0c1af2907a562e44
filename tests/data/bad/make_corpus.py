#!/usr/bin/env python3
"""Regenerates the bad-input corpus in this folder (tiny files, committed). Each case is listed in
EXPECTED.tsv with the substrings its error message must contain; tests/core/io/bad_input_test.cpp walks it."""
import os
import shutil
import struct

HERE = os.path.dirname(os.path.abspath(__file__))
PROPS = ["x", "y", "z", "f_dc_0", "f_dc_1", "f_dc_2", "opacity", "scale_0", "scale_1", "scale_2",
         "rot_0", "rot_1", "rot_2", "rot_3"]


def header(n, fmt="binary_little_endian", props=None, extra=""):
    lines = ["ply", f"format {fmt} 1.0", f"element vertex {n}"]
    lines += [p if p.startswith("property") else f"property float {p}" for p in (props or PROPS)]
    return ("\n".join(lines) + "\n" + extra + "end_header\n").encode()


def record(i):
    return [0.1 * i, 0.2, 0.3, 0.5, 0.5, 0.5, 1.0, -3.0, -3.0, -3.0, 1.0, 0.0, 0.0, 0.0]


def binary(rows):
    return b"".join(struct.pack("<14f", *r) for r in rows)


def write(name, data):
    path = os.path.join(HERE, name)
    os.makedirs(os.path.dirname(path), exist_ok=True)
    with open(path, "wb") as f:
        f.write(data if isinstance(data, bytes) else data.encode())


def main():
    for entry in os.listdir(HERE):
        p = os.path.join(HERE, entry)
        if os.path.isdir(p):
            shutil.rmtree(p)
        elif entry not in ("make_corpus.py", "EXPECTED.tsv"):
            os.remove(p)

    write("truncated.ply", header(3) + binary([record(i) for i in range(3)])[:100])
    write("huge_count.ply", header(10**12) + binary([record(0)]))
    write("list_on_vertex.ply", header(1, props=["property list uchar float x"] + PROPS[1:]) + b"\x01" + binary([record(0)])[:56])
    rows = [record(i) for i in range(3)]
    rows[1][0] = float("nan")
    write("nan_position.ply", header(3) + binary(rows))
    write("zero_quaternion.ply", header(2, "ascii") +
          b"0 0 0 0.5 0.5 0.5 1 -3 -3 -3 1 0 0 0\n0.1 0 0 0.5 0.5 0.5 1 -3 -3 -3 0 0 0 0\n")
    write("wrong_magic.ply", b"plx\n" + header(1)[4:] + binary([record(0)]))
    write("missing_property.ply", header(1, props=PROPS[:-1]) + struct.pack("<13f", *record(0)[:-1]))
    write("face_list_too_long.ply", b"ply\nformat binary_little_endian 1.0\nelement face 1\n"
          b"property list uint int vertex_indices\n" + header(1)[len("ply\nformat binary_little_endian 1.0\n"):] +
          struct.pack("<I", 0xFFFFFFFF) + binary([record(0)]))
    write("bad_size.splat", bytes(70))
    write("zero_quaternion.splat", struct.pack("<6f", 0, 0, 0, 0.1, 0.1, 0.1) + bytes([200, 100, 50, 255, 128, 128, 128, 128]))

    write("malformed_json/transforms_train.json", '{"camera_angle_x": 0.69,\n "frames": [\n  {"file_path": "./train/r_0",}\n ]}\n')
    write("wrong_type_json/transforms_train.json",
          '{"camera_angle_x": 0.69, "frames": [\n'
          ' {"file_path": "./a", "transform_matrix": [[1,0,0,0],[0,1,0,0],[0,0,1,4],[0,0,0,1]]},\n'
          ' {"file_path": "./b", "transform_matrix": "identity"}]}\n')
    write("missing_images/transforms.json",
          '{"fl_x": 100, "fl_y": 100, "cx": 8, "cy": 8, "w": 16, "h": 16, "frames": [\n'
          ' {"file_path": "images/0001.png", "transform_matrix": [[1,0,0,0],[0,1,0,0],[0,0,1,4],[0,0,0,1]]},\n'
          ' {"file_path": "images/0002.png", "transform_matrix": [[1,0,0,0],[0,1,0,0],[0,0,1,4],[0,0,0,1]]}]}\n')

    # COLMAP: a text model whose camera is FOV (a distortion model the loader does not undistort).
    write("colmap_unsupported_model/sparse/0/cameras.txt", "# CAMERA_ID MODEL WIDTH HEIGHT PARAMS[]\n"
          "1 PINHOLE 16 16 20 20 8 8\n7 FOV 16 16 20 20 8 8 0.9\n")
    write("colmap_unsupported_model/sparse/0/images.txt", "1 1 0 0 0 0 0 4 7 a.png\n\n")
    write("colmap_unsupported_model/sparse/0/points3D.txt", "1 0 0 0 255 0 0 0.5 1 0\n")
    # COLMAP: binary model whose cameras.bin ends inside the first camera's parameters.
    cams = struct.pack("<Q", 1) + struct.pack("<iiQQ", 1, 1, 16, 16) + struct.pack("<4d", 20, 20, 8, 8)
    write("colmap_truncated/sparse/0/cameras.bin", cams[:40])
    write("colmap_truncated/sparse/0/images.bin", struct.pack("<Q", 0))
    write("colmap_truncated/sparse/0/points3D.bin", struct.pack("<Q", 0))
    # COLMAP: images.bin declaring 2^40 observations for its one image.
    images = struct.pack("<Q", 1) + struct.pack("<i7di", 1, 1, 0, 0, 0, 0, 0, 4, 1) + b"a.png\0" + struct.pack("<Q", 2**40)
    write("colmap_huge_observations/sparse/0/cameras.bin", cams)
    write("colmap_huge_observations/sparse/0/images.bin", images)
    write("colmap_huge_observations/sparse/0/points3D.bin", struct.pack("<Q", 0))


if __name__ == "__main__":
    main()
