#!/bin/sh
# Regenerate config/broun_hall_marked/: the planner marks Broun Hall's map from
# candidates.yaml (library.yaml, marking.png), then `world` hangs its places and proposed
# objects in the building (world.yaml, world_library.yaml, generated pictures in images/ and
# textures/). Deterministic. The field of view, and --reach (a place covers the cells that see
# its trigger and each of its objects within the range SIFT matches it): docs/marking.md "A
# building the planner marked".
set -e
cd "$(dirname "$0")/../config/broun_hall_marked"
rm -rf images textures
kidnap_recovery mark --map map.yaml --candidates candidates.yaml --fov 1.8,14 \
    --threshold 0.6 --start 2.2,1.5 --reach -o library.yaml --plot marking.png
kidnap_recovery world --map map.yaml --library library.yaml -o world.yaml
