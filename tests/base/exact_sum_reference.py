#!/usr/bin/env python3
"""Reference values of tests/base/exact_sum_test.cc: the terms of each case
drawn by the same splitmix64 generator as the test, summed exactly as
rationals (fractions.Fraction) and rounded once (float(Fraction) rounds to
nearest, ties to even). Prints the bit patterns the test compares with."""
import struct
from fractions import Fraction

MASK = (1 << 64) - 1


def splitmix(state):
    state = (state + 0x9E3779B97F4A7C15) & MASK
    z = state
    z = ((z ^ (z >> 30)) * 0xBF58476D1CE4E5B9) & MASK
    z = ((z ^ (z >> 27)) * 0x94D049BB133111EB) & MASK
    return state, z ^ (z >> 31)


def terms(seed, n, low, high, mirrored):
    """n doubles with biased exponents in [low, high]; if mirrored, each is
    followed by its negative times (1 + 2^-52) -- heavy cancellation."""
    state, out = seed, []
    while len(out) < n:
        state, r = splitmix(state)
        state, e = splitmix(state)
        bits = (r & (1 << 63)) | ((low + e % (high - low + 1)) << 52) | (r & ((1 << 52) - 1))
        x = struct.unpack("<d", struct.pack("<Q", bits))[0]
        out.append(x)
        if mirrored:
            out.append(-x * (1 + 2.0 ** -52))
    return out


def bits(x):
    return struct.unpack("<Q", struct.pack("<d", x))[0]


CASES = [  # name, seed, n, low, high, mirrored: as in exact_sum_test.cc
    ("full_range", 1, 20000, 1, 2000, False),
    ("moderate", 2, 20000, 1023 - 40, 1023 + 40, False),
    ("cancellation", 3, 10000, 1023 - 60, 1023 + 60, True),
    ("subnormal", 4, 20000, 0, 3, False),
]
for name, seed, n, low, high, mirrored in CASES:
    t = terms(seed, n, low, high, mirrored)
    exact = sum((Fraction(x) for x in t), Fraction(0))
    print(f"{name}: 0x{bits(float(exact)):016x}  # {float(exact)!r}")
