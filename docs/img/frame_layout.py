#!/usr/bin/env python3
"""Draws docs/img/frame_layout.svg: the 32-byte modem frame and the five payload layouts.
Run: python3 docs/img/frame_layout.py  (writes the SVG next to this script)."""
import os

BYTE_W, X0 = 30, 20
frame = [  # (first byte, bytes, label, colour)
    (0, 1, "v|t", "#f4d35e"), (1, 1, "src", "#ee964b"), (2, 1, "dst", "#ee964b"),
    (3, 4, "counter (32 bit)", "#9bc1bc"), (7, 15, "payload (120 bits, MSB first)", "#cfe8a9"),
    (22, 8, "tag: MAC, issue 7 (64 bit)", "#e0b1cb"), (30, 2, "CRC-16", "#f95738"),
]
payloads = {  # (label, bits)
    "Request (1)": [("id", 12), ("north", 20), ("east", 20), ("depth", 13),
                              ("course", 12), ("speed", 10), ("Tr", 22), ("eps", 11)],
    "Proceed (2)": [("id", 12), ("ETA", 22), ("tf", 20), ("north", 20), ("east", 20),
                    ("depth", 13), ("res", 13)],
    "Cancel (3)": [("id", 12), ("rsn", 4), ("north", 20), ("east", 20), ("depth", 13),
                   ("reserved", 51)],
    "Ack (4)": [("acked counter", 32), ("reserved", 88)],
    "LeaderStatus (5)": [("north", 20), ("east", 20), ("depth", 13), ("course", 12),
                         ("speed", 10), ("fix time", 22), ("res", 23)],
}
colours = {"id": "#f4d35e", "north": "#9bc1bc", "east": "#9bc1bc", "depth": "#5ca4a9",
           "course": "#ee964b", "speed": "#ee964b", "Tr": "#e0b1cb", "eps": "#e0b1cb",
           "ETA": "#e0b1cb", "tf": "#e0b1cb", "fix time": "#e0b1cb", "rsn": "#f95738",
           "acked counter": "#9bc1bc"}
out = []
W = X0 * 2 + 32 * BYTE_W
H = 470
out.append(f'<svg xmlns="http://www.w3.org/2000/svg" width="{W}" height="{H}" '
           f'font-family="sans-serif" font-size="11">')
out.append(f'<rect width="{W}" height="{H}" fill="white"/>')
out.append(f'<text x="{X0}" y="22" font-size="15" font-weight="bold">Mission message frame '
           f'v1: 32 bytes = one WHOI Micro-Modem rate-0 packet</text>')
y = 60
for first, n, label, col in frame:
    x = X0 + first * BYTE_W
    out.append(f'<rect x="{x}" y="{y}" width="{n * BYTE_W}" height="34" fill="{col}" '
               f'stroke="black"/>')
    out.append(f'<text x="{x + n * BYTE_W / 2}" y="{y + 21}" text-anchor="middle">{label}</text>')
for b in range(32):
    out.append(f'<text x="{X0 + b * BYTE_W + BYTE_W / 2}" y="{y - 5}" text-anchor="middle" '
               f'font-size="9" fill="#555">{b}</text>')
# coverage brackets
def bracket(b0, b1, yy, text):
    xa, xb = X0 + b0 * BYTE_W, X0 + b1 * BYTE_W
    out.append(f'<path d="M{xa},{yy - 6} V{yy} H{xb} V{yy - 6}" fill="none" stroke="black"/>')
    out.append(f'<text x="{(xa + xb) / 2}" y="{yy + 13}" text-anchor="middle">{text}</text>')
bracket(0, 22, y + 50, "MAC input: bytes 0..21 (header, counter, payload)")
bracket(0, 30, y + 80, "CRC-16/CCITT-FALSE input: bytes 0..29 (checked before the MAC)")
# payloads
BIT_W = 6.5
y = 215
out.append(f'<text x="{X0}" y="{y - 12}" font-size="13" font-weight="bold">Payload bits '
           f'0..119 (bytes 7..21), MSB first; "res" = reserved, must be zero. Byte 0: version (high nibble) | type (low nibble)</text>')
for name, fields in payloads.items():
    assert sum(b for _, b in fields) == 120, name
    out.append(f'<text x="{X0}" y="{y + 16}" font-weight="bold">{name}</text>')
    x = X0 + 140
    pos = 0
    for label, bits in fields:
        col = colours.get(label, "#eeeeee")
        w = bits * BIT_W
        out.append(f'<rect x="{x:.1f}" y="{y}" width="{w:.1f}" height="24" fill="{col}" '
                   f'stroke="black"/>')
        out.append(f'<text x="{x + w / 2:.1f}" y="{y + 16}" text-anchor="middle">{label}</text>')
        out.append(f'<text x="{x + 1:.1f}" y="{y + 34}" font-size="8" fill="#555">{pos}</text>')
        x += w
        pos += bits
    y += 46
out.append(f'<text x="{X0}" y="{y + 6}" font-size="10" fill="#333">positions 0.125 m '
           f'(+-65536 m), depth 0.125 m (0..1000 m), course 2pi/4096, speed 0.01 m/s (0..10), '
           f'times 0.5 s (0..2097151.5 s), eps 1 s (0..2047 s), tf 0.5 s</text>')
out.append('</svg>')
path = os.path.join(os.path.dirname(os.path.abspath(__file__)), "frame_layout.svg")
with open(path, "w") as f:
    f.write("\n".join(out) + "\n")
print(path)
