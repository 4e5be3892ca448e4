#!/bin/sh
# The project's pending study pours, in the order they are needed (issue 33), each one resumable:
# run this again on any machine (after `make venv`) and it goes on where the last run stopped;
# finished runs are never poured again. Commit what lands with commit_finished.sh (below).
#   nohup sh bench/studies/queue.sh > runs/queue.log 2>&1 &
#   while sleep 600; do for s in orientation_16 orientation; do sh bench/studies/commit_finished.sh $s; done; done &
# Stop: kill this shell first, then `pkill -TERM -f "bin/dimerviz study"` (an unfinished run is
# poured again from its start, or resumed from its last checkpoint).
# 1. The orientation arms to their counts (orientation_16.toml), 2. the hard row to its counts
#    (orientation.toml: 8 at alpha 2, 21 at 1.4), both complete on 2026-12-24; then row 9's study.
# No pass here gives --seeds: a study run with fewer seeds than its file rewrites the folder's
# study.json to that count, and the folder's tables then show only those seeds.
set -e
cd "$(dirname "$0")/../.."
D=".venv/bin/dimerviz"
O16="--config bench/studies/orientation_16.toml --out bench/studies/orientation_16 --jobs 2 --adopt bench/studies/orientation"
HARD="--config bench/studies/orientation.toml --out bench/studies/orientation --jobs 2 --adopt bench/studies/protocol --adopt bench/studies/orientation_16"
nice $D study $O16
nice $D study $HARD
nice $D study --config bench/studies/protocol.toml --out bench/studies/protocol --jobs 2 \
  --adopt bench/studies/orientation --adopt bench/studies/rate
