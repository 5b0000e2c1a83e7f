#!/usr/bin/env bash
# Peak RSS of `chi-plan plan` under a byte cap, beside the bytes the search counted: the
# README's figure for the 512² random map's longest problem (max_bytes 256 MiB, k = 100 000).
#
#   scripts/peak_rss.sh [CHI_PLAN_BINARY [MAX_BYTES [K]]]
#
# Needs GNU time (/usr/bin/time) and ../shared/maps beside the checkout.
set -euo pipefail
root="$(cd "$(dirname "$0")/.." && pwd)"
bin=${1:-$root/target/release/chi-plan}
max_bytes=${2:-268435456}
k=${3:-100000}
map="$root/../shared/maps/movingai/random512-10-1.map"
scene=$(mktemp --suffix=.json)
trap 'rm -f "$scene"' EXIT
# The scenario file's last problem: 98 0 → 480 511 (cell centres).
cat > "$scene" <<JSON
{"map": {"file": "$map"}, "start": [98.5, 0.5], "goal": [480.5, 511.5],
 "query": {"k": $k, "max_bytes": $max_bytes}}
JSON
/usr/bin/time -f "peak RSS %M KB, %e s" "$bin" plan --quiet "$scene" --format json |
  python3 -c 'import json, sys
d = json.load(sys.stdin); s = d["stats"]
print(len(d["classes"]), "classes, stop", s["stop"], "| stats.bytes", s["bytes"], "+ memo_bytes", s["memo_bytes"])'
