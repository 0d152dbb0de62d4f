#!/usr/bin/env python3
"""scripts/results_figures.py CAMPAIGN_DIR OUT_PREFIX — copy the charts of a campaign's
aggregate.html (the success-rate bars and one Fig. 16 box plot per scenario, inline SVG written by
`rdv-sim merge`) into standalone SVG files, for docs/results.md:
    python3 scripts/results_figures.py out/campaign docs/img/results
writes docs/img/results_success.svg and docs/img/results_fig16_<scenario>.svg."""
import re
import sys

html = open(sys.argv[1] + "/aggregate.html", encoding="utf-8").read()
svgs = re.findall(r'<svg xmlns="http://www.w3.org/2000/svg" class="([a-z0-9]+)".*?</svg>', html, re.S)
blocks = re.findall(r'(<svg xmlns="http://www.w3.org/2000/svg" class="[a-z0-9]+".*?</svg>)', html, re.S)
n16 = 0
for cls, block in zip(svgs, blocks):
    if cls == "success":
        name = sys.argv[2] + "_success.svg"
    else:
        key = re.search(r"<text[^>]*>([^<:]+): final rendezvous time", block)
        name = sys.argv[2] + "_fig16_" + (key.group(1) if key else str(n16)) + ".svg"
        n16 += 1
    with open(name, "w", encoding="utf-8") as f:
        f.write('<?xml version="1.0" encoding="UTF-8"?>\n' + block + "\n")
    print(name)
