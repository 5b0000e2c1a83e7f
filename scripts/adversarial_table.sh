#!/usr/bin/env bash
# The README's table of adversarial scenes: for each scene of tests/scenes/adversarial/,
# `chi-plan plan --verify SCENE --format json` under /usr/bin/time, one markdown row each
# (stop, classes, expansions, stats.bytes, wall seconds, peak RSS in MB).
#
#   scripts/adversarial_table.sh [BINARY]      (default target/release/chi-plan, built)
set -euo pipefail
root="$(cd "$(dirname "$0")/.." && pwd)"
bin="${1:-}"
if [ -z "$bin" ]; then
  cargo build -q --release --manifest-path "$root/Cargo.toml" --bin chi-plan
  bin="$root/target/release/chi-plan"
fi
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
echo "| Scene | Stop | Classes | Expansions | \`stats.bytes\` | Wall (s) | Peak RSS (MB) |"
echo "|---|---|---|---|---|---|---|"
for s in "$root"/tests/scenes/adversarial/*.json; do
  name=$(basename "$s" .json)
  /usr/bin/time -f "%e %M" -o "$tmp/time" "$bin" plan --quiet --verify "$s" --format json \
    > "$tmp/out.json" 2> "$tmp/err" || true
  read -r wall kb < "$tmp/time"
  python3 - "$tmp/out.json" "$name" "$wall" "$kb" <<'PY'
import json, sys
path, name, wall, kb = sys.argv[1:]
try:
    s = json.load(open(path))["stats"]
    d = json.load(open(path))
    row = [s["stop"], str(len(d["classes"])), f'{s["expansions"]:,}', f'{s["bytes"]:,}']
except Exception as e:
    row = ["error", "", "", ""]
print(f"| `{name}` | " + " | ".join(row) + f" | {float(wall):.1f} | {int(kb) // 1000} |")
PY
done
