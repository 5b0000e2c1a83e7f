#!/usr/bin/env bash
# Byte-compares what two chi-plan binaries print and draw for every shipped scene and map:
# the check a change that must not change behaviour (a restructuring) passes.
#
#   scripts/compare_outputs.sh OLD_BINARY NEW_BINARY [MAPS_DIR]
#
# OLD_BINARY is typically built from a worktree of the commit before the change:
#   git worktree add /tmp/before HEAD~1 && cargo build --release --manifest-path /tmp/before/Cargo.toml --bin chi-plan
# MAPS_DIR defaults to ../shared/maps beside the checkout (see its README.md); without it
# only the scenes are compared. Outputs: k = 3 plans of every example, adversarial and
# fuzz-corpus scene (errors included), smoothed plans of the examples, plans of every map's last scenario (and its k = 10 smoothed), map-info of every
# map, and SVG and PNG pictures of the example scenes and the default job.
set -euo pipefail
root="$(cd "$(dirname "$0")/.." && pwd)"
old=$(realpath "$1"); new=$(realpath "$2")
maps=${3:-$root/../shared/maps}
out=$(mktemp -d)

snap() {
  local bin=$1 dir=$2
  mkdir -p "$dir"
  for s in "$root"/examples/scenes/*.json "$root"/tests/scenes/adversarial/*.json "$root"/fuzz/corpus/scene/*.json; do
    "$bin" plan --quiet "$s" > "$dir/scene_$(basename "$s")" 2>&1 || true
  done
  for s in "$root"/examples/scenes/*.json; do
    name=$(basename "$s" .json)
    "$bin" plan --quiet "$s" --svg "$dir/$name.svg" --png "$dir/$name.png" > /dev/null 2>&1 || true
  done
  (cd "$dir" && "$bin" --quiet > default_job.txt 2>&1 || true)
  # Smoothing, with relaxation rounds (static and space-time scenes).
  for s in "$root"/examples/scenes/*.json; do
    "$bin" plan --quiet "$s" --smooth --smooth-rounds 2 > "$dir/smooth_$(basename "$s")" 2>&1 || true
  done
  if [ -d "$maps" ]; then
    for m in "$maps"/movingai/*.map; do
      read -r _ _ _ _ sx sy gx gy _ <<< "$(tail -1 "$m.scen")"
      "$bin" plan --quiet --map "$m" --start "$sx.5,$sy.5" --goal "$gx.5,$gy.5" --k 3 \
        > "$dir/map_$(basename "$m").json" 2>&1 || true
      "$bin" plan --quiet --map "$m" --start "$sx.5,$sy.5" --goal "$gx.5,$gy.5" --k 10 --smooth \
        > "$dir/smooth_map_$(basename "$m").json" 2>&1 || true
    done
    for m in "$maps"/warframe/*.3dmap; do
      read -r sx sy sz gx gy gz _ <<< "$(tail -1 "$m.3dscen")"
      "$bin" plan --quiet --map "$m" --start "$sx.5,$sy.5,$sz.5" --goal "$gx.5,$gy.5,$gz.5" --k 2 \
        > "$dir/map_$(basename "$m").json" 2>&1 || true
    done
    # Maps with their own conventions: unknown cells free or blocked, a grown robot.
    if [ -f "$maps/octomap/geb079.bt" ]; then
      "$bin" plan --quiet --map "$maps/octomap/geb079.bt" --unknown free --start 0.04,0.04,1.0 \
        --goal 20.04,0.04,1.0 --k 3 > "$dir/geb079_free.json" 2>&1 || true
      "$bin" plan --quiet --map "$maps/octomap/geb079.bt" --start 0.04,0.04,1.0 \
        --goal 20.04,0.04,1.0 --k 3 > "$dir/geb079_blocked.json" 2>&1 || true
    fi
    if [ -f "$maps/ros/turtlebot3_world.yaml" ]; then
      "$bin" plan --quiet --map "$maps/ros/turtlebot3_world.yaml" --unknown free \
        --start 0.025,0.025 --goal -1.5,1.025 --k 3 > "$dir/turtlebot.json" 2>&1 || true
    fi
    if [ -f "$maps/movingai/16room_001.map" ]; then
      "$bin" plan --quiet --map "$maps/movingai/16room_001.map" --start 18.5,491.5 \
        --goal 454.5,42.5 --k 3 --robot-radius 1.5 > "$dir/rooms_radius.json" 2>&1 || true
    fi
    for m in "$maps"/movingai/*.map "$maps"/octomap/*.bt "$maps"/ros/*.yaml "$maps"/warframe/*.3dmap; do
      "$bin" map-info "$m" > "$dir/info_$(basename "$m").txt" 2>&1 || true
    done
  fi
}

snap "$old" "$out/old"
snap "$new" "$out/new"
n=$(find "$out/old" -type f | wc -l)
if diff -rq "$out/old" "$out/new"; then
  echo "identical: $n outputs ($out)"
else
  echo "outputs differ (see $out/old and $out/new)"
  exit 1
fi
