#!/bin/sh
# Regenerate config/broun_hall_marked/: the planner marks Broun Hall's map from
# candidates.yaml (library.yaml, marking.png), then `world` hangs its places and proposed
# objects in the building (world.yaml, world_library.yaml, generated pictures in textures/),
# and the proposed objects are photographed there with the simulated camera (images/).
# Deterministic. The field of view, and --reach (a place covers the cells that see its trigger
# within the range ORB finds it, 13 m at 1280x720, and each of its objects within the range
# SIFT matches it): docs/marking.md "A building the planner marked".
set -e
cd "$(dirname "$0")/../config/broun_hall_marked"
rm -rf images textures
kidnap_recovery mark --map map.yaml --candidates candidates.yaml --fov 1.8,14 \
    --threshold 0.6 --start 2.2,1.5 --reach -o library.yaml --plot marking.png
kidnap_recovery world --map map.yaml --library library.yaml -o world.yaml
# the planner's proposed objects' photos, taken in the world as a person would for the library
# (the simulated camera, seed 0); the objects Broun Hall's library holds keep its photos
photos=$(mktemp -d)
kidnap_recovery photograph --world world.yaml --library world_library.yaml --out "$photos"
for f in images/*.png; do cp "$photos/$(basename "$f")" "$f"; done
rm -rf "$photos"
