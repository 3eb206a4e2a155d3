#!/usr/bin/python3
"""Fixtures of tests/io/hdf5_attribute_test.cpp. Run from this folder.

attribute_overrun.h5: the shape of a fuzz_hdf5 finding (a heap-use-after-free inside libhdf5 1.10.8,
H5Aexists -> H5O__attr_exists -> H5O__msg_iterate_real, from phm's lookup of `sample_rate`). It is
fuzz/corpus/hdf5/recording.h5 (written by h5py, fuzz/corpus/make_binary_seeds.py) with one byte
changed, the one the fuzzer changed: the dataspace size of the `sample_rate` attribute message of
/bearing1/acc goes from 8 to 264 bytes in a 64-byte message, so libhdf5 copies the attribute's value
from 192 bytes past the object header's chunk.

continuation_loop.h5: the same seed with the null message that ends /bearing1/acc's object header
(48 bytes at byte 2048) turned into a continuation message pointing back at the header's own chunk:
a walk that followed it would go round the same chunk again and again.

attributes_v1.h5, attributes_latest.h5: valid files (h5py, libver "earliest" = version 1 object
headers, and "latest" = version 2 headers) whose dataset and group carry attributes of every datatype
class h5py writes (integers, floats, fixed and variable-length strings, a compound, an enumeration,
an array, a boolean, an empty attribute, a multi-dimensional one): phm must read them as before, with
the sample rate of the group's `sample_rate` attribute.
Version 2 headers hold modification times, so attributes_latest.h5 differs in those bytes at each run.
"""
import struct
from pathlib import Path

import h5py
import numpy as np

seed = bytearray((Path(__file__).resolve().parents[4] / "fuzz/corpus/hdf5/recording.h5").read_bytes())
# The attribute message: version 1, reserved, name size 12, datatype size 20, dataspace size 8, "sample_rate".
at = seed.find(b"\x01\x00\x0c\x00\x14\x00\x08\x00sample_rate\x00")
assert at > 0 and seed.find(b"sample_rate", at + 20) < 0, "the seed changed"
struct.pack_into("<H", seed, at + 6, 264)
Path("attribute_overrun.h5").write_bytes(bytes(seed))
struct.pack_into("<H", seed, at + 6, 8)  # the seed again

# The null message (type 0, 48 bytes) after the attribute: type 0x10, its chunk's address and size.
null = at - 8 + 8 + 64
assert struct.unpack_from("<HH", seed, null) == (0, 48), "the seed changed"
chunk = 0x738  # /bearing1/acc's header at 0x728, its messages from 16 bytes on, 256 of them
assert struct.unpack_from("<BxHII", seed, chunk - 16) == (1, 6, 1, 256), "the seed changed"
struct.pack_into("<HH", seed, null, 0x10, 48)
struct.pack_into("<QQ", seed, null + 8, chunk, 256)
Path("continuation_loop.h5").write_bytes(bytes(seed))


def attributes(obj):
    obj.attrs["int8"] = np.int8(-3)
    obj.attrs["uint64"] = np.uint64(2**63)
    obj.attrs["float32_be"] = np.array(1.5, dtype=">f4")
    obj.attrs["vector"] = np.arange(5, dtype=np.float64)
    obj.attrs["matrix"] = np.arange(12, dtype=np.int16).reshape(3, 4)
    obj.attrs["text"] = "variable-length UTF-8"
    obj.attrs["texts"] = ["a", "bc", "def"]
    obj.attrs["fixed"] = np.bytes_(b"fixed-size ASCII")
    obj.attrs["flag"] = True
    obj.attrs["empty"] = h5py.Empty("f8")
    obj.attrs["pair"] = np.array((1, 2.5), dtype=[("id", "<i4"), ("value", "<f8")])
    obj.attrs.create("level", 2, dtype=h5py.enum_dtype({"low": 0, "mid": 1, "high": 2}, basetype="u1"))
    obj.attrs.create("triple", np.arange(6, dtype=np.int32).reshape(2, 3), dtype=np.dtype(("<i4", (3,))))


for name, libver in (("attributes_v1.h5", "earliest"), ("attributes_latest.h5", "latest")):
    with h5py.File(name, "w", libver=libver) as f:
        g = f.create_group("run")
        g.attrs["sample_rate"] = 1000.0
        attributes(g)
        d = g.create_dataset("x", data=np.arange(16, dtype=np.float64))
        attributes(d)
