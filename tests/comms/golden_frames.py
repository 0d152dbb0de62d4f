#!/usr/bin/env python3
"""Independent reference for docs/mission-messages.md: packs the golden frames of
tests/comms/test_comms_codec.cpp from the documented layout (not from the C++ code).
Run: python3 tests/comms/golden_frames.py   (prints the C++ arrays pasted into the test)."""
import binascii

def pack(fields):
    """fields: list of (code, bits, signed); MSB first; pads to 120 bits with zeros."""
    v, n = 0, 0
    for code, bits, signed in fields:
        if signed:
            assert -(1 << (bits - 1)) <= code < (1 << (bits - 1))
            code &= (1 << bits) - 1
        assert 0 <= code < (1 << bits)
        v = (v << bits) | code
        n += bits
    assert n <= 120
    v <<= 120 - n
    return v.to_bytes(15, "big")

def frame(version, mtype, src, dst, counter, payload, tag=0):
    b = bytes([(version << 4) | mtype, src, dst]) + counter.to_bytes(4, "big") + payload
    b += tag.to_bytes(8, "big")
    crc = binascii.crc_hqx(b, 0xFFFF)  # CRC-16/CCITT-FALSE: poly 0x1021, init 0xFFFF
    return b + crc.to_bytes(2, "big")

P = lambda m: (round(m * 8), 20, True)      # position, 0.125 m
D = lambda m: (round(m * 8), 13, False)     # depth, 0.125 m
A = lambda code: (code, 12, False)          # angle code, 4096 per turn
S = lambda mps: (round(mps * 100), 10, False)
T = lambda s: (round(s * 2), 22, False)     # mission time, 0.5 s
E = lambda s: (round(s), 11, False)         # tolerance, 1 s
F = lambda s: (round(s * 2), 20, False)     # duration, 0.5 s
R = lambda rid: (rid, 12, False)

golden = {
    "kGoldenRequest": frame(1, 1, 1, 2, 0x01020304, pack([
        R(0xABC), P(-1234.5), P(30000.25), D(250.125), A(1024), S(2.5), T(1800.0), E(300)])),
    "kGoldenProceed": frame(1, 2, 2, 1, 7, pack([
        R(0xABC), T(1795.5), F(1650.0), P(100.0), P(-200.0), D(50.0)])),
    "kGoldenCancel": frame(1, 3, 2, 1, 8, pack([
        R(5), (2, 4, False), P(0.125), P(-0.125), D(1000.0)])),
    "kGoldenAck": frame(1, 4, 1, 2, 0xA0B0C0D0, pack([(0x01020304, 32, False)])),
    "kGoldenLeaderStatus": frame(1, 5, 1, 255, 9, pack([
        P(1000.0), P(2000.0), D(30.0), A(3072), S(2.0), T(1200.5)])),
}
for name, b in golden.items():
    assert len(b) == 32
    rows = [", ".join(f"0x{x:02X}" for x in b[i:i + 16]) for i in (0, 16)]
    print(f"const std::uint8_t {name}[32] = {{\n    {rows[0]},\n    {rows[1]}}};")
