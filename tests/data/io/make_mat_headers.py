#!/usr/bin/python3
"""Fixtures of tests/io/mat_header_test.cpp: .mat v5 files whose array header libmatio 1.5.23 reads
in a way that allocates a size the file cannot hold (docs/fuzzing.md, "Findings"). Run from this folder.

mat_dims_type.mat (not written here): fuzz_mat's reproducer kept byte for byte (an out-of-memory,
  malloc(4278190089)): the fourth array's dimensions tag says type 21 instead of miINT32, so libmatio
  leaves the dimensions unread and takes them (1 x 0xff000006) for the name's tag.
mat_compressed_name.mat: scipy.io.savemat with compression; the compressed variable's name tag is
  patched to declare 0xfffffff0 bytes and the array recompressed (libmatio allocates the name).
mat_cell_count.mat: an uncompressed 1 x 1 x 3 cell whose dimensions are patched to 1 x 1 x 50,000,000
  (libmatio allocates 400 MB of cell pointers and lists 50 million cells while reading the names)."""
import struct
import zlib

import numpy as np
import scipy.io


def elements(raw):
    """(offset, type, count) of each top-level element after the 128-byte header."""
    at = 128
    while at + 8 <= len(raw):
        t, n = struct.unpack_from("<II", raw, at)
        yield at, t, n
        at += 8 + (n if t == 15 else (n + 7) // 8 * 8)


scipy.io.savemat("/tmp/phm_mat_c.mat", {"signal": np.arange(64.0)}, do_compression=True)
raw = bytearray(open("/tmp/phm_mat_c.mat", "rb").read())
at, t, n = next(elements(raw))
assert t == 15, "savemat did not compress"
inner = bytearray(zlib.decompress(bytes(raw[at + 8:at + 8 + n])))
# inner: miMATRIX tag (8), flags (16), dimensions tag + 2 dims (16), name tag at 40
name_type, name_len = struct.unpack_from("<II", inner, 40)
assert (name_type, name_len) == (1, 6), (name_type, name_len)
struct.pack_into("<I", inner, 44, 0xFFFFFFF0)
packed = zlib.compress(bytes(inner))
out = raw[:at] + struct.pack("<II", 15, len(packed)) + packed
open("mat_compressed_name.mat", "wb").write(bytes(out))

scipy.io.savemat("/tmp/phm_mat_cell.mat", {"c": np.array([[np.arange(3.0)]], dtype=object)}, do_compression=False)
raw = bytearray(open("/tmp/phm_mat_cell.mat", "rb").read())
at, t, n = next(elements(raw))
assert t == 14 and raw[at + 16] == 1, "not an uncompressed cell array"
assert struct.unpack_from("<IIIII", raw, at + 24) == (5, 12, 1, 1, 3)  # savemat writes a 1 x 1 x 3 cell
struct.pack_into("<I", raw, at + 40, 50_000_000)
open("mat_cell_count.mat", "wb").write(bytes(raw))
