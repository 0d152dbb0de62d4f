#!/usr/bin/env python3
"""Checks that CRC-16/CCITT (0x1021) over the 240 covered bits of a frame (plus its own 16 bits)
misses no 1-, 2- or 3-bit error, by enumerating error syndromes (the CRC is linear, so an error
pattern goes undetected exactly when the XOR of its bits' syndromes is zero).
Run: python3 tests/comms/crc_distance.py"""

def crc0(bits, n=240):  # zero-initialised CRC of an n-bit message given as an int, MSB first
    c = 0
    for i in range(n - 1, -1, -1):
        b, top = (bits >> i) & 1, (c >> 15) & 1
        c = (c << 1) & 0xFFFF
        if b ^ top:
            c ^= 0x1021
    return c

syn = [crc0(1 << (239 - i)) for i in range(240)] + [1 << (15 - j) for j in range(16)]
index = {}
for i, v in enumerate(syn):
    index.setdefault(v, []).append(i)
one = sum(1 for v in syn if v == 0)
two = sum(len(v) * (len(v) - 1) // 2 for v in index.values())
three = sum(1 for a in range(256) for b in range(a + 1, 256)
            for c in index.get(syn[a] ^ syn[b], []) if c > b)
print(f"undetected: 1-bit {one}, 2-bit {two}, 3-bit {three} (of 256, 32640, 2763520)")
