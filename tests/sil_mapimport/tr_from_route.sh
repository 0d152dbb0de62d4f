#!/bin/sh
# rdv-maptool scenario --tr-route-factor (scripts/tight-window.sh): the route search's earliest
# arrival is printed and the scenario's Tr is ceil(factor x it). The Oygarden pair winds round
# the skerries (route ~2060 s against 1172 s in a straight line).
#   tr_from_route.sh MAPTOOL DATA_DIR TMP_DIR
set -e
maptool=$1 data=$2 tmp=$3
mkdir -p "$tmp"
out=$("$maptool" scenario --map "$data/maps/no_oygarden_skerries.pgm" --start 4.903284,60.406188 \
  --point 4.916998,60.431601 --tr-route-factor 1.05 --eps-s 60 --no-currents --no-obstacles \
  --link-key 00112233445566778899aabbccddeeff --out "$tmp/cli_site_route.json")
echo "$out"
route=$(echo "$out" | sed -n 's/.*earliest arrival \([0-9.]*\) s.*/\1/p')
tr=$(sed -n 's/.*"tr_s": \([0-9.]*\).*/\1/p' "$tmp/cli_site_route.json")
echo "route $route s, Tr $tr s"
awk -v r="$route" -v t="$tr" 'BEGIN { c = int(1.05 * r); if (c < 1.05 * r) c += 1; exit !(r > 2000 && t == c) }'
