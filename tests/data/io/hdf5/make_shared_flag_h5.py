#!/usr/bin/python3
"""Fixtures of two walk rules (tests/io/hdf5_corrupt_test.cpp): the shared-message flag on messages
libhdf5 cannot share, and a chunked layout's element size. Run from this folder.

layout_shared_flag.h5: a fuzz_hdf5 finding byte for byte (seed 37 of the session 8 campaign, after
2,360,229 executions; not written by this script): a chunked dataset /x whose layout message, turned
into version 1 with chunk dimensions of 0, carries the flags 0x13 (constant, shared, 0x10). libhdf5
1.10.8 shares only dataspaces, datatypes, fill values, filter pipelines and attributes; it reads a
layout's body as the layout whatever the flag says, and divides by the dimension of 0 in
H5D__chunk_set_info under H5Dopen2 (SIGFPE; main's phm exited 136). The walk had skipped the message
as a reference to elsewhere.

chunk_element_size.h5: a fuzz_hdf5 finding byte for byte (seed 41 of the session 9 campaign, after
77,499 executions; not written by this script): chunk_unfiltered_size.h5 (an earlier reproducer) with
one byte changed, the chunked layout's last dimension, which must be the element size (8), now
0x4f000008. libhdf5 1.10.8 does not compare them; the product of the dimensions overflowed the walk's
4 GB bound, so the stored chunks of 59-75 bytes were not compared with the 64 bytes of a chunk, and
libhdf5 copied past a chunk's buffer (heap-buffer-overflow in H5D__select_read).

continuation_shared.h5: continuation_loop.h5 (make_attribute_h5.py) with the shared flag set on the
continuation message that points back at its own chunk: libhdf5 follows a continuation whatever its
flags, so the walk must too.
"""
from pathlib import Path

raw = bytearray(Path("continuation_loop.h5").read_bytes())
null = raw.find(bytes([0x10, 0, 48, 0]))  # the continuation message's type and size
assert null > 0 and raw.find(bytes([0x10, 0, 48, 0]), null + 1) < 0, "the seed changed"
raw[null + 4] |= 0x02
Path("continuation_shared.h5").write_bytes(bytes(raw))
