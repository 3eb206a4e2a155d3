#!/usr/bin/python3
"""Fixtures of tests/io/hdf5_attribute_test.cpp for a fuzz_hdf5 out-of-memory (libFuzzer's malloc
limit: 2,147,483,712 bytes asked for inside H5Dread). Run from this folder.

element_size_oom.h5 is the fuzzer's reproducer (a mutation of the chunked + gzip seed, 4,522 bytes):
its dataset /x is 32 floats of 268,435,464 bytes each (the datatype message's size field, byte 860),
and libhdf5 sizes its conversion buffer by that element size (8 x 268,435,464 bytes). Its chunk index
also claims 167,772,160 stored bytes, so the stored-size allowance of a filtered dataset (1032 x) did
not stop it.

chunk_claims.h5 is the same file with the element size set back to 8 bytes: a dataset of 256 bytes
whose chunk index claims 160 MB in a 4.5 kB file, which only the stored-size check can refuse.
"""
import struct
from pathlib import Path

raw = bytearray(Path("element_size_oom.h5").read_bytes())
assert len(raw) == 4522 and struct.unpack_from("<I", raw, 860)[0] == 268435464, "the reproducer changed"
struct.pack_into("<I", raw, 860, 8)
Path("chunk_claims.h5").write_bytes(bytes(raw))

# element_size_wide.h5: element_size_oom.h5 with the layout's last chunk dimension (byte 959: the
# element size, IV.A.2.i) made to agree with the 268,435,464-byte datatype, so that the walk's
# rule that they agree passes and the reader's bound on element sizes is what refuses it.
raw = bytearray(Path("element_size_oom.h5").read_bytes())
assert raw[944:947] == bytes([3, 2, 2]) and struct.unpack_from("<I", raw, 959)[0] == 8, "the reproducer changed"
struct.pack_into("<I", raw, 959, 268435464)
Path("element_size_wide.h5").write_bytes(bytes(raw))
