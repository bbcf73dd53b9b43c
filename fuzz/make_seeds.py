#!/usr/bin/env python3
"""Writes the seed corpus of the fuzz harnesses into fuzz/corpus/<harness>/ (small files, all generated here).

Usage: fuzz/make_seeds.py [CORPUS_DIR]. The place-model seeds are written by the package's own `train` tool from the
labelled-map seeds (see fuzz/README.md); this script writes everything else and is deterministic.
"""
import json
import math
import os
import struct
import sys
import zlib

SEP = b"\n--8<--\n"


def write(folder, name, data):
    os.makedirs(folder, exist_ok=True)
    with open(os.path.join(folder, name), "wb") as f:
        f.write(data if isinstance(data, bytes) else data.encode())


def room_ranges(n, fov, half_w=2.0, half_h=3.0):
    """Beam lengths from the centre of a half_w x half_h rectangle (m), n beams over fov rad from -fov/2."""
    out = []
    inc = fov / n
    for i in range(n):
        a = -fov / 2 + i * inc
        c, s = abs(math.cos(a)), abs(math.sin(a))
        out.append(min(half_w / c if c > 1e-9 else 1e9, half_h / s if s > 1e-9 else 1e9))
    return out, inc


def laser_seed(mode, angle_min, inc, rmin, rmax, lmax, ranges, beams=None):
    b = struct.pack("<B5d", mode, angle_min, inc, rmin, rmax, lmax)
    if beams is not None:
        b += struct.pack("<I", beams)
    return b + struct.pack("<%df" % len(ranges), *ranges)


def pgm(width, height, pixels):
    return b"P5\n%d %d\n255\n" % (width, height) + bytes(pixels)


def png_gray(width, height, pixels):
    def chunk(tag, body):
        return struct.pack(">I", len(body)) + tag + body + struct.pack(">I", zlib.crc32(tag + body) & 0xFFFFFFFF)

    raw = b"".join(b"\x00" + bytes(pixels[r * width:(r + 1) * width]) for r in range(height))
    return (b"\x89PNG\r\n\x1a\n" + chunk(b"IHDR", struct.pack(">IIBBBBB", width, height, 8, 0, 0, 0, 0)) +
            chunk(b"IDAT", zlib.compress(raw, 9)) + chunk(b"IEND", b""))


def small_map(width=16, height=10):
    """Occupied border, free inside; label 1 on the left half, 2 on the right half of the free cells."""
    occ, lab = [], []
    for r in range(height):
        for c in range(width):
            border = r in (0, height - 1) or c in (0, width - 1)
            occ.append(0 if border else 254)
            lab.append(0 if border else (1 if c < width // 2 else 2))
    return occ, lab


MAP_YAML = ("image: map.png\nresolution: 0.05\norigin: [-0.4, -0.25, 0.0]\nnegate: 0\noccupied_thresh: 0.65\n"
            "free_thresh: 0.196\n")
LABELS_YAML = "labels:\n  image: labels.png\n  classes: {1: corridor, 2: office}\n"


def main():
    root = sys.argv[1] if len(sys.argv) > 1 else os.path.join(os.path.dirname(os.path.abspath(__file__)), "corpus")

    # Scans: a 360-degree room, a 180-degree scan with NaN/Inf/negative/zero beams, a reversed scan, a zero and a NaN
    # increment, a repeated (large) scan, a raw CleanScan, a scan with range_max = +Inf and an L_max.
    d = os.path.join(root, "fuzz_laser_features")
    r360, inc360 = room_ranges(360, 2 * math.pi)
    r180, inc180 = room_ranges(181, math.pi)
    bad = list(r180)
    bad[3], bad[10], bad[20], bad[30], bad[40] = float("nan"), float("inf"), -1.0, 0.0, float("-inf")
    write(d, "room_360", laser_seed(0, -math.pi, inc360, 0.02, 30.0, 0.0, r360))
    write(d, "room_180_bad_beams", laser_seed(0, -math.pi / 2, inc180, 0.02, 30.0, 10.0, bad))
    write(d, "reversed_raw_counts", laser_seed(1, math.pi / 2, -inc180, 0.0, 5.0, 0.0, r180))
    write(d, "zero_increment", laser_seed(0, 0.0, 0.0, 0.0, 5.0, 0.0, r180[:8]))
    write(d, "nan_increment", laser_seed(0, 0.0, float("nan"), 0.0, 5.0, 0.0, r180[:8]))
    write(d, "repeated_100000", laser_seed(8, -math.pi, 2 * math.pi / 100000, 0.02, 30.0, 0.0, r360[:45],
                                           beams=100000))
    write(d, "raw_clean_scan", laser_seed(4 | 16, -math.pi, inc360, 0.0, 0.0, 8.0, r360))
    write(d, "inf_range_max", laser_seed(0, -math.pi, inc360, 0.0, float("inf"), 8.0,
                                         [float("inf")] * 90 + r360[90:]))
    write(d, "empty", laser_seed(0, 0.0, 0.01, 0.0, 5.0, 0.0, []))

    # LaserScan messages: field mode (7 float32 + ranges) and ROS wire format.
    d = os.path.join(root, "fuzz_scan_conversion")
    write(d, "fields_360", b"\x00" + struct.pack("<7f", -math.pi, math.pi, inc360, 0.0, 0.1, 0.02, 30.0) +
          struct.pack("<%df" % len(r360), *r360))
    write(d, "fields_bad", b"\x00" + struct.pack("<7f", 0.0, 0.0, 0.0, 0.0, 0.0, 5.0, 1.0) +
          struct.pack("<4f", float("nan"), float("inf"), -1.0, 0.0))

    def wire(frame, ranges, intensities):
        return (b"\x01" + struct.pack("<III", 7, 100, 5) + struct.pack("<I", len(frame)) + frame +
                struct.pack("<7f", -math.pi / 2, math.pi / 2, inc180, 0.0, 0.1, 0.02, 30.0) +
                struct.pack("<I%df" % len(ranges), len(ranges), *ranges) +
                struct.pack("<I%df" % len(intensities), len(intensities), *intensities))

    write(d, "wire_180", wire(b"laser", r180, [1.0] * len(r180)))
    write(d, "wire_bad_beams", wire(b"base_laser_link", bad, []))

    # Scan sequences (*.scans.jsonl).
    d = os.path.join(root, "fuzz_scan_sequence")

    def line(t, ranges, label="corridor", pose=(1.0, 2.0, 0.5), odom=None, **extra):
        o = {"t": t, "angle_min": -math.pi / 2, "angle_increment": math.pi / (len(ranges) - 1 or 1),
             "range_min": 0.02, "range_max": 30.0, "ranges": ranges, "label": label,
             "pose": list(pose) if pose else None, "odom": list(odom) if odom else None}
        o.update(extra)
        return json.dumps(o)

    plain = [round(v, 3) for v in r180[::10]]
    write(d, "two_lines", line(0.0, plain) + "\n" + line(0.1, plain, "office", odom=(0.0, 0.0, 0.1)) + "\n")
    write(d, "special_values", '{"t": 1.5, "angle_min": -1.5, "angle_increment": 0.5, "range_min": 0.0, '
                               '"range_max": 5.0, "ranges": [1.0, null, "inf", "-inf", "NaN", NaN, Infinity, '
                               '-Infinity, 2.5], "label": "unlabelled", "pose": null}\r\n\n   \n')
    write(d, "extra_keys", line(2.0, [1.0, 2.0, 3.0], "kitchen", pose=None, intensities=[1, 2, 3], note="x") + "\n")
    write(d, "bad_beam", '{"t": 0, "angle_min": 0, "angle_increment": 0.1, "range_min": 0, "range_max": 5, '
                         '"ranges": [1, true], "label": "a"}\n')

    # Labelled maps: YAML, then the map image, then the label image.
    d = os.path.join(root, "fuzz_labelled_map")
    occ, lab = small_map()
    write(d, "pgm_with_labels", (MAP_YAML + LABELS_YAML).encode() + SEP + pgm(16, 10, occ) + SEP + pgm(16, 10, lab))
    write(d, "png_with_labels", (MAP_YAML + LABELS_YAML).encode() + SEP + png_gray(16, 10, occ) + SEP +
          png_gray(16, 10, lab))
    write(d, "png_no_labels_negate_scale", MAP_YAML.replace("negate: 0", "negate: 1").encode() + b"mode: scale\n" +
          SEP + png_gray(16, 10, occ))
    write(d, "huge_declared_png", MAP_YAML.encode() + SEP + png_gray(1, 1, [0])[:16] +
          struct.pack(">II", 1000000, 1000000) + png_gray(1, 1, [0])[24:])
    write(d, "unlisted_label_id", (MAP_YAML + "labels: {image: labels.png, classes: {1: corridor}}\n").encode() +
          SEP + pgm(16, 10, occ) + SEP + pgm(16, 10, [3 if v == 2 else v for v in lab]))
    # The same maps as plain files, for `train` (the place-model seeds) and the file-robustness test.
    maps = os.path.join(root, "..", "seed_maps")
    write(maps, "map.yaml", MAP_YAML + LABELS_YAML)
    write(maps, "map.png", png_gray(16, 10, occ))
    write(maps, "labels.png", png_gray(16, 10, lab))


if __name__ == "__main__":
    main()
