#!/usr/bin/python3
"""The shared-message flag on messages libhdf5 cannot share (tests/io/hdf5_corrupt_test.cpp). Run from
this folder.

layout_shared_flag.h5: a fuzz_hdf5 finding byte for byte (seed 37 of the session 8 campaign, after
2,360,229 executions; not written by this script): a chunked dataset /x whose layout message, turned
into version 1 with chunk dimensions of 0, carries the flags 0x13 (constant, shared, 0x10). libhdf5
1.10.8 shares only dataspaces, datatypes, fill values, filter pipelines and attributes; it reads a
layout's body as the layout whatever the flag says, and divides by the dimension of 0 in
H5D__chunk_set_info under H5Dopen2 (SIGFPE; main's phm exited 136). The walk had skipped the message
as a reference to elsewhere.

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
