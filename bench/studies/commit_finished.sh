#!/bin/sh
# Commit the runs of a study under bench/studies that finished since the last commit (their
# analysis.json exists), one commit each time it is called: a session that ends keeps them.
#   sh bench/studies/commit_finished.sh orientation
set -e
cd "$(dirname "$0")/../.."
study="bench/studies/$1"
for a in "$study"/runs/*/analysis.json; do
  d=$(dirname "$a")
  git add "$d/params.json" "$d/run.json" "$d/analysis.json" 2>/dev/null || true
  [ -f "$d/replay.json" ] && git add "$d/replay.json"
done
git add "$study/study.json"
n=$(git diff --cached --name-only -- "$study" | grep -c analysis.json || true)
[ "$n" -gt 0 ] && git commit -q -m "bench: $1 study: $n more finished run(s) ($(ls "$study"/runs/*/analysis.json | wc -l) in all)" -- "$study" && echo "committed $n"
exit 0
