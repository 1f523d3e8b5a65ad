#!/usr/bin/env python3
"""Writes tiny seed files for fuzz_ply, fuzz_pcd and fuzz_las into fuzz/corpus/.

Seeds are assembled here from the format descriptions (not by georeg itself),
one per major code path: ASCII/binary LE/BE PLY with a face list element, PCD
ascii/binary/binary_compressed (with an LZF back reference) and an organized
cloud, LAS 1.2 format 1, 1.3 format 3, 1.4 format 7 with a WKT VLR.
Usage: python3 fuzz/make_corpus.py [out_dir]   (default: fuzz/corpus)
"""
import os
import struct
import sys

out = sys.argv[1] if len(sys.argv) > 1 else os.path.join(os.path.dirname(__file__), "corpus")


def write(reader, name, data):
    d = os.path.join(out, reader)
    os.makedirs(d, exist_ok=True)
    with open(os.path.join(d, name), "wb") as f:
        f.write(data)


# ---- PLY
pts = [(0.0, 0.0, 0.0, 0.01, 3, 2), (1.5, -2.0, 3.25, 0.02, 4, 1), (7.0, 8.0, -9.0, 0.03, 5, 0)]
head = ("element vertex 3\nproperty float x\nproperty float y\nproperty float z\nproperty float t\n"
        "property ushort ring\nproperty uchar label\nelement face 1\nproperty list uchar int vertex_indices\n"
        "end_header\n")
ascii_body = "".join("%g %g %g %g %d %d\n" % p for p in pts) + "3 0 1 2\n"
write("ply", "ascii.ply", ("ply\nformat ascii 1.0\ncomment seed\n" + head + ascii_body).encode())
for fmt, e in (("binary_little_endian", "<"), ("binary_big_endian", ">")):
    body = b"".join(struct.pack(e + "ffffHB", *p) for p in pts) + struct.pack(e + "Biii", 3, 0, 1, 2)
    write("ply", fmt + ".ply", ("ply\nformat %s 1.0\n" % fmt + head).encode() + body)
write("ply", "double_map.ply",
      b"ply\nformat binary_little_endian 1.0\ncomment crs EPSG:25832\nelement vertex 2\nproperty double x\n"
      b"property double y\nproperty double z\nproperty uint8 label\nend_header\n"
      + struct.pack("<dddB", 356000.5, 5655000.25, 40.0, 2) + struct.pack("<dddB", 356001.5, 5655001.25, 41.0, 1))

# ---- PCD
fields = ("VERSION 0.7\nFIELDS x y z intensity ring time\nSIZE 4 4 4 4 2 4\nTYPE F F F F U F\nCOUNT 1 1 1 1 1 1\n"
          "WIDTH 3\nHEIGHT 1\nVIEWPOINT 0 0 0 1 0 0 0\nPOINTS 3\n")
rows = [(1.0, 2.0, 3.0, 10.0, 0, 0.0), (4.0, 5.0, 6.0, 20.0, 1, 0.05), (float("nan"), 0.0, 0.0, 0.0, 2, 0.09)]
write("pcd", "ascii.pcd", (fields + "DATA ascii\n" + "".join("%s %s %s %s %d %s\n" % r for r in rows)).encode())
rec = "<ffffHf"
write("pcd", "binary.pcd", (fields + "DATA binary\n").encode() + b"".join(struct.pack(rec, *r) for r in rows))
# binary_compressed: field-major data; LZF = literal runs (<= 32 bytes) + one back reference.
raw = b"".join(b"".join(struct.pack("<" + t, r[k]) for r in rows) for k, t in enumerate("ffffHf"))
lzf = b""
i = 0
while i < len(raw):
    n = min(32, len(raw) - i)
    lzf += bytes([n - 1]) + raw[i:i + n]
    i += n
write("pcd", "binary_compressed.pcd",
      (fields + "DATA binary_compressed\n").encode() + struct.pack("<II", len(lzf), len(raw)) + lzf)
# An organized 1 x 2 cloud whose LZF stream uses a back reference.
one = struct.pack("<f", 1.0)
lzf2 = bytes([3]) + one + bytes([(2 << 5) | 0, 3])  # literal 4 bytes, then copy 4 bytes from 4 back
write("pcd", "organized_backref.pcd",
      b"FIELDS x\nSIZE 4\nTYPE F\nWIDTH 1\nHEIGHT 2\nDATA binary_compressed\n"
      + struct.pack("<II", len(lzf2), 8) + lzf2)
write("pcd", "count_padding.pcd",
      b"FIELDS x y z n _\nSIZE 4 4 4 4 1\nTYPE F F F F U\nCOUNT 1 1 1 3 2\nWIDTH 1\nDATA ascii\n1 2 3 0 0 1 0 0\n")


# ---- LAS
def las(minor, fmt, reclen, points, vlrs=b"", nvlr=0, wkt_bit=False):
    hs = {2: 227, 3: 235, 4: 375}[minor]
    n = len(points)
    h = b"LASF" + struct.pack("<HH", 1, (0x10 if wkt_bit else 0) | 1) + bytes(16)
    h += struct.pack("<BB", 1, minor) + b"seed".ljust(32, b"\0") + b"make_corpus".ljust(32, b"\0")
    h += struct.pack("<HHHIIBHI", 1, 2024, hs, hs + len(vlrs), nvlr, fmt, reclen, 0 if fmt >= 6 else n)
    h += struct.pack("<5I", *([0 if fmt >= 6 else n] + [0] * 4))
    h += struct.pack("<3d", 0.001, 0.001, 0.001) + struct.pack("<3d", 356000.0, 5655000.0, 0.0)
    h += struct.pack("<6d", 356010.0, 356000.0, 5655010.0, 5655000.0, 50.0, 0.0)
    if minor >= 3:
        h += struct.pack("<Q", 0)
    if minor >= 4:
        h += struct.pack("<QIQ", 0, 0, n) + struct.pack("<15Q", *([n] + [0] * 14))
    assert len(h) == hs
    return h + vlrs + b"".join(points)


p1 = [struct.pack("<iiiHBBbBHd", 1000 * k, 2000 * k, 3000 * k, 100 * k, 1 | (1 << 3), 2, 0, 0, 1, 1e5 + k)
      for k in range(3)]
write("las", "las12_format1.las", las(2, 1, 28, p1))
p3 = [struct.pack("<iiiHBBbBHdHHH", 10 * k, 20 * k, 30 * k, k, 1 | (1 << 3), 6, -5, 0, 2, 2e5 + k, 1, 2, 3)
      for k in range(2)]
write("las", "las13_format3.las", las(3, 3, 34, p3))
wkt = b'PROJCS["ETRS89 / UTM zone 32N",AUTHORITY["EPSG","25832"]]\0'
vlr = struct.pack("<H", 0) + b"LASF_Projection".ljust(16, b"\0") + struct.pack("<HH", 2112, len(wkt))
vlr += b"OGC WKT".ljust(32, b"\0") + wkt
p7 = [struct.pack("<iiiHBBBBhHdHHH", 5 * k, 6 * k, 7 * k, 9, 1 | (1 << 4), 0, 6, 0, -100, 3, 3e5 + k, 10, 20, 30)
      for k in range(3)]
write("las", "las14_format7_wkt.las", las(4, 7, 36, p7, vlr, 1, True))
