#!/usr/bin/env bash
# scripts/gshhg_extract.sh — a small real coastline extract as a GeoPackage: the GSHHG shorelines
# (levels 1 land, 2 lake, 3 island in lake, 4 pond in island) of a lon/lat box, through GMT
# (Debian gmt + gmt-gshhg-full) and GDAL's ogr2ogr (gdal-bin). Every polygon is whole: the script
# fails if a shoreline touches the box edge (make the box larger), so the extract never holds a
# polygon closed along an arbitrary cut, and if a lake lies in the box without the land around it.
#
#   scripts/gshhg_extract.sh OUT.gpkg WEST/EAST/SOUTH/NORTH [RESOLUTION]
#
# RESOLUTION is GMT's -D letter (f full, h high, i, l, c; default f). The shipped extract
# (sil/data/coast/README.md) is
#   scripts/gshhg_extract.sh sil/data/coast/sa_sjb_reevesby_gshhg_f.gpkg 136.18/136.36/-34.63/-34.47
# and the same command makes the same bytes again (tests/sil_mapimport checks it when GMT is
# installed): the GeoPackage's timestamp is pinned to GSHHG 2.3.7's release date.
set -euo pipefail

if (($# < 2 || $# > 3)); then
  echo "usage: $0 OUT.gpkg WEST/EAST/SOUTH/NORTH [RESOLUTION f|h|i|l|c]" >&2
  exit 2
fi
out=$1
region=$2
res=${3:-f}
for tool in gmt ogr2ogr python3; do
  if ! command -v "$tool" > /dev/null; then
    echo "$0: '$tool' not found (scripts/setup.sh installs gmt, gmt-gshhg, gdal-bin)" >&2
    exit 1
  fi
done
if [[ ! $res =~ ^[fhilc]$ ]]; then
  echo "$0: resolution '$res' is not one of f h i l c" >&2
  exit 2
fi

tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
out_abs=$(realpath -m "$out")
# One call dumps every level; each segment's header names its level ("> Shore Bin # n, Level L").
# GMT writes gmt.history into the working directory: run it in the temporary one.
(cd "$tmp" && gmt coast -R"$region" -D"$res" -M -W0.1p > shore.txt)

# GMT's multisegment text -> GeoJSON polygons with their GSHHG level. Checks what a polygon
# extract needs: closed rings of at least 4 positions, none on the box edge, and every lake,
# island in a lake or pond inside a polygon of the level above it (a box inside a continent
# would otherwise hold its lakes without the land around them).
cat > "$tmp/to_geojson.py" << 'PY'
import json, re, sys
region, res, path = sys.argv[1], sys.argv[2], sys.argv[3]
west, east, south, north = (float(v) for v in region.split("/"))
rings, level, current = [], None, []
with open(path) as f:
    for line in f:
        if line.startswith(">"):
            if current:
                rings.append((level, current))
            m = re.search(r"Level (\d)", line)
            if not m:
                sys.exit(f"gshhg_extract: a segment header without a level: {line.strip()}")
            level, current = int(m.group(1)), []
        elif line.strip():
            lon, lat = (float(v) for v in line.split()[:2])
            current.append([lon, lat])
if current:
    rings.append((level, current))

def bbox(ring):
    xs, ys = [p[0] for p in ring], [p[1] for p in ring]
    return min(xs), min(ys), max(xs), max(ys)

boxes = [(lv, bbox(r)) for lv, r in rings]
features = []
for lv, ring in rings:
    where = f"level {lv} shoreline starting at {ring[0][0]} {ring[0][1]}"
    if ring[0] != ring[-1] or len(ring) < 4:
        sys.exit(f"gshhg_extract: {where} is not a closed ring: make the box larger")
    if any(p[0] in (west, east) or p[1] in (south, north) for p in ring):
        sys.exit(f"gshhg_extract: {where} touches the box edge {region}: make the box larger")
    if lv > 1:
        x0, y0, x1, y1 = bbox(ring)
        if not any(l == lv - 1 and b[0] <= x0 and b[1] <= y0 and b[2] >= x1 and b[3] >= y1 for l, b in boxes):
            sys.exit(f"gshhg_extract: {where} has no level {lv - 1} polygon around it in the box "
                     "(the box lies inside a landmass it does not hold whole)")
    features.append({"type": "Feature", "properties": {"level": lv},
                     "geometry": {"type": "Polygon", "coordinates": [ring]}})
if not features:
    sys.exit(f"gshhg_extract: no GSHHG shoreline in {region} (resolution {res})")
json.dump({"type": "FeatureCollection", "features": features}, sys.stdout)
PY
python3 "$tmp/to_geojson.py" "$region" "$res" "$tmp/shore.txt" > "$tmp/extract.geojson"

case $res in
  f) pkg=gmt-gshhg-full ;;
  h) pkg=gmt-gshhg-high ;;
  *) pkg=gmt-gshhg-low ;;
esac
gmt_version=$(gmt --version)
gshhg_version=$(dpkg-query -W -f='${Version}' "$pkg" 2> /dev/null || echo unknown)
rm -f "$out_abs"
OGR_CURRENT_DATE=2017-06-15T00:00:00Z ogr2ogr -q -f GPKG "$out_abs" "$tmp/extract.geojson" \
  -nln gshhg -a_srs EPSG:4326 -nlt POLYGON \
  -lco "DESCRIPTION=GSHHG 2.3.7 (Wessel & Smith; LGPL-3+) resolution $res, levels 1-4, box $region; GMT $gmt_version coast -M from Debian gmt-gshhg $gshhg_version"
count=$(python3 -c "import json,sys; print(len(json.load(open(sys.argv[1]))['features']))" "$tmp/extract.geojson")
echo "gshhg_extract: wrote $out: $count polygons (GSHHG resolution $res, box $region, GMT $gmt_version)"
