#!/usr/bin/python3
"""Golden values of phm's random streams, computed independently of the C++ code.

The generators are written here from the published reference algorithms:
  * SplitMix64: Steele, Lea & Flood (2014), as in Vigna's splitmix64.c (next(): x += 0x9E3779B97F4A7C15,
    then the two xor-shift-multiply rounds and a final xor-shift);
  * xoshiro256** 1.0: Blackman & Vigna (2018), xoshiro256starstar.c (result = rotl(s1*5, 7)*9), its
    state seeded with four consecutive SplitMix64 outputs as the authors recommend;
and phm's documented derived streams (docs/conventions.md, "Randomness and seeds"):
  * derive_seed(seed, stream) = mix(mix(seed) ^ mix(stream + 0x632BE59BD9B4E019)), mix = one SplitMix64 step
    applied to a value (x + gamma, then the rounds);
  * uniform01 = (x >> 11) * 2^-53, uniform01_open_low = ((x >> 11) + 1) * 2^-53;
  * uniform_index(n): reject x > 2^64-1 - (2^64 mod n), return x mod n;
  * standard_normal: Box-Muller with u1 from uniform01_open_low, u2 from uniform01, sqrt(-2 ln u1) cos(2 pi u2);
  * shuffle: Fisher-Yates from the back, j = uniform_index(i) swapped with i-1, i = n..2.
Run: /usr/bin/python3 tests/data/core/make_rng_golden.py  (writes rng_golden.json beside this script)
"""
import json
import math
import os

M = (1 << 64) - 1
GAMMA = 0x9E3779B97F4A7C15


def mix(x):
    z = (x + GAMMA) & M
    z = ((z ^ (z >> 30)) * 0xBF58476D1CE4E5B9) & M
    z = ((z ^ (z >> 27)) * 0x94D049BB133111EB) & M
    return z ^ (z >> 31)


def rotl(x, k):
    return ((x << k) | (x >> (64 - k))) & M


class Xoshiro256ss:
    def __init__(self, seed):
        # splitmix64.c: each next() adds gamma to the state and mixes; four calls fill s[0..3].
        self.s = [mix((seed + k * GAMMA) & M) for k in range(4)]

    def next(self):
        s = self.s
        result = (rotl((s[1] * 5) & M, 7) * 9) & M
        t = (s[1] << 17) & M
        s[2] ^= s[0]
        s[3] ^= s[1]
        s[1] ^= s[2]
        s[0] ^= s[3]
        s[2] ^= t
        s[3] = rotl(s[3], 45)
        return result


def derive_seed(seed, stream):
    return mix(mix(seed) ^ mix((stream + 0x632BE59BD9B4E019) & M))


def uniform01(g):
    return (g.next() >> 11) * 2.0 ** -53


def uniform01_open_low(g):
    return ((g.next() >> 11) + 1) * 2.0 ** -53


def uniform_index(g, n):
    excess = (M % n + 1) % n
    limit = M - excess
    x = g.next()
    while x > limit:
        x = g.next()
    return x % n


def standard_normal(g):
    u1 = uniform01_open_low(g)
    u2 = uniform01(g)
    return math.sqrt(-2.0 * math.log(u1)) * math.cos(2.0 * math.pi * u2)


def shuffle(values, g):
    v = list(values)
    for i in range(len(v), 1, -1):
        j = uniform_index(g, i)
        v[i - 1], v[j] = v[j], v[i - 1]
    return v


def main():
    out = {}
    out["splitmix64"] = [[x, mix(x)] for x in (0, 1, 42, M)]
    out["derive_seed"] = [[s, k, derive_seed(s, k)] for s in (0, 42, M) for k in (0, 1, 7, 1000)]
    out["xoshiro256ss"] = []
    for seed in (0, 42, 123, M):
        g = Xoshiro256ss(seed)
        out["xoshiro256ss"].append({"seed": seed, "outputs": [g.next() for _ in range(8)]})
    g = Xoshiro256ss(42)
    out["uniform01_seed42"] = [uniform01(g) for _ in range(8)]
    g = Xoshiro256ss(42)
    out["uniform01_open_low_seed42"] = [uniform01_open_low(g) for _ in range(8)]
    g = Xoshiro256ss(7)
    out["standard_normal_seed7"] = [standard_normal(g) for _ in range(16)]
    # One generator, in order: small n, a power of two, and n = 2^63 + 1 where about half of all
    # draws are rejected (the rejection branch runs).
    g = Xoshiro256ss(9)
    ns = [1, 2, 3, 7, 10, 1000, 1 << 32, (1 << 63) + 1, (1 << 63) + 1, (1 << 63) + 1]
    out["uniform_index_seed9"] = [[n, uniform_index(g, n)] for n in ns]
    g = Xoshiro256ss(5)
    out["shuffle_0_to_19_seed5"] = shuffle(range(20), g)
    path = os.path.join(os.path.dirname(os.path.abspath(__file__)), "rng_golden.json")
    with open(path, "w") as f:
        json.dump(out, f, separators=(",", ":"))
        f.write("\n")


if __name__ == "__main__":
    main()
