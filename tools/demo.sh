#!/usr/bin/env bash
# The main job (`make run`): the Broun Hall library and a replayed match-then-vote.
set -euo pipefail
cd "$(dirname "$0")/.."
kidnap_recovery library show config/broun_hall/library.yaml --no-images
echo
echo "Replaying the vote of a robot facing place B (thesis Figure 20):"
kidnap_recovery vote config/broun_hall/library.yaml test/data/reports_place_b.yaml
