#!/usr/bin/python3
"""Fixtures of tests/io/mat_sizes_test.cpp: .mat files on which libmatio 1.5.23 allocates sizes the
file cannot hold, past the checks phm had before (docs/fuzzing.md, "Findings"). Run from this folder.

mat_v4_byte_order.mat: a v4 file, one 4 x 1 double 'acc', then a header whose type is stored big
  endian as 1 (text). libmatio takes the byte order of the other fields from the type's digit M (0:
  little endian), not from the order the type was found in, so it reads the big-endian name length 9
  as 150,994,944 and allocates it (fuzz_mat: 380 MB resident and 3 s for a 615-byte file).
mat_many_claims.mat: three uncompressed double variables that each store one double but declare
  1 x 100,000, beside a compressed variable of ~3 kB random bytes. Each declared count was only
  compared with the largest element of the file (1032 x the compressed bytes), so libmatio allocated
  and phm kept 100,000 doubles per variable, mostly never written (40 such variables: 2.4 GB resident
  from a 6 kB file).
mat_nested_cell.mat: scipy.io.savemat with compression of a 1 x 1 cell holding a 1 x 3 cell; the
  inner cell's dimensions patched to 1 x 50,000,000 and the array recompressed. Only the first
  header of a compressed variable was checked; libmatio allocates 400 MB of cell pointers for the
  inner cell and lists it.
mat_v4_name_rss.mat: the same with the name length stored as bytes 00 00 00 70: 112 for phm's old
  big-endian reading (a name that fits), 1,879,048,192 for libmatio. That allocation is below
  libFuzzer's 2 GB malloc limit but ASan's large-allocation path touches it: "out-of-memory (used:
  2062Mb; limit: 2048Mb)" with no single large malloc, the signature of the CI pass's finding.
mat_v4_big_endian.mat: a valid big-endian v4 file (type 1000: M = 1), 'x' = 1..8 as 8 x 1 doubles.
mat_cell_beside.mat: scipy.io.savemat with compression of the unpatched nested cell beside 'x' =
  0..63: valid, read as the one numeric variable."""
import struct
import zlib

import numpy as np
import scipy.io


def tag(data_type, count):
    return struct.pack("<II", data_type, count)


def padded(b):
    return b + b"\0" * (-len(b) % 8)


def v5_matrix(name, cls, dims, data_type, data):
    body = tag(6, 8) + struct.pack("<II", cls, 0)
    body += tag(5, 4 * len(dims)) + padded(struct.pack("<%di" % len(dims), *dims))
    body += tag(1, len(name)) + padded(name)
    body += tag(data_type, len(data)) + padded(data)
    return tag(14, len(body)) + body


V5_HEADER = b"MATLAB 5.0 MAT-file, written by make_mat_sizes.py".ljust(116, b" ") + b"\0" * 8 + b"\x00\x01IM"

# v4: header = type, rows, columns, imaginary, name length (int32 each), the name, the data.
v4 = struct.pack("<5i", 0, 4, 1, 0, 4) + b"acc\0" + struct.pack("<4d", 1.0, 2.0, 3.0, 4.0)
v4 += struct.pack(">5i", 1, 1, 1, 0, 9) + b"rpm\0\0\0\0\0\0" + struct.pack(">d", 1.0)
open("mat_v4_byte_order.mat", "wb").write(v4)
rss = v4[:56] + struct.pack(">4i", 1, 1, 1, 0) + bytes([0, 0, 0, 0x70]) + b"rpm".ljust(112, b"\0") + struct.pack(">d", 1.0)
open("mat_v4_name_rss.mat", "wb").write(rss)
big = struct.pack(">5i", 1000, 8, 1, 0, 2) + b"x\0" + struct.pack(">8d", *range(1, 9))
open("mat_v4_big_endian.mat", "wb").write(big)

out = V5_HEADER
for k in range(3):
    out += v5_matrix(b"v%d" % k, 6, [1, 100_000], 9, struct.pack("<d", 1.0))  # class double, miDOUBLE
noise = np.random.default_rng(15).integers(0, 256, 3000, dtype=np.uint8).tobytes()
packed = zlib.compress(v5_matrix(b"z", 9, [1, len(noise)], 2, noise))  # class uint8, miUINT8
out += tag(15, len(packed)) + packed
open("mat_many_claims.mat", "wb").write(out)

outer, inner_cell = np.empty((1, 1), dtype=object), np.empty((1, 3), dtype=object)
for k in range(3):
    inner_cell[0, k] = np.arange(2.0)
outer[0, 0] = inner_cell
scipy.io.savemat("mat_cell_beside.mat", {"c": outer, "x": np.arange(64.0)}, do_compression=True)
scipy.io.savemat("/tmp/phm_mat_nested.mat", {"c": outer}, do_compression=True)
raw = open("/tmp/phm_mat_nested.mat", "rb").read()
data_type, count = struct.unpack_from("<II", raw, 128)
assert data_type == 15, "savemat did not compress"
inner = bytearray(zlib.decompress(raw[136:136 + count]))
# inner: the outer cell (tag 8, flags 16, dims 16, name 8) then the nested cell's miMATRIX at 48,
# its dimensions (1, 3) at 80
assert struct.unpack_from("<II", inner, 48)[0] == 14 and struct.unpack_from("<ii", inner, 80) == (1, 3)
struct.pack_into("<i", inner, 84, 50_000_000)
packed = zlib.compress(bytes(inner))
open("mat_nested_cell.mat", "wb").write(raw[:128] + tag(15, len(packed)) + packed)
