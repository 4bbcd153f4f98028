#!/usr/bin/env bash
# Runs one libFuzzer harness for N executions (default 10^6) on a corpus seeded with the shared
# data sets (../shared/data: every track and vehicle file), with a per-input timeout and a
# memory limit; exits non-zero on a crash, leak, timeout or out-of-memory. Crash inputs are
# written to $PITWALL_FUZZ_ARTIFACTS (default: fuzz-artifacts next to the harness).
#   tests/fuzz/run.sh build-fuzz/bin/fuzz_track 1000000
set -euo pipefail
harness=$1
runs=${2:-1000000}
here=$(cd "$(dirname "$0")" && pwd)
data=${PITWALL_DATA_DIR:-$here/../../../shared/data}
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
corpus=$work/corpus
mkdir -p "$corpus"
name=$(basename "$harness")
# Seeds: the request parsers' own (tests/fuzz/seeds/<harness>: requests as the docs, the CLI
# and the tests send them); the file parsers get every data file under 200 KB.
if [ -d "$here/seeds/$name" ]; then
  cp "$here/seeds/$name"/* "$corpus/"
else
  while IFS= read -r -d '' f; do
    case "$name" in
      fuzz_track) { printf '\0'; cat "$f"; } > "$corpus/$(basename "$f").seed" ;;  # hint byte first
      *) cp "$f" "$corpus/" ;;
    esac
  done < <(find "$data" -type f -size -200k \( -name '*.csv' -o -name '*.yaml' -o -name '*.json' \
             -o -name '*.txt' \) -print0)
fi
artifacts=${PITWALL_FUZZ_ARTIFACTS:-$(dirname "$harness")/fuzz-artifacts}
mkdir -p "$artifacts"
echo "fuzz: $name, $runs runs, $(ls "$corpus" | wc -l) seeds, artifacts in $artifacts"
# PITWALL_FUZZ_SECONDS caps the wall time (0: none); PITWALL_FUZZ_MAX_LEN the input size
# (default 200 KB: whole seed files; longer seeds are cut to it).
"$harness" -runs="$runs" -max_total_time="${PITWALL_FUZZ_SECONDS:-0}" -max_len="${PITWALL_FUZZ_MAX_LEN:-200000}" -timeout=20 -rss_limit_mb=2048 -print_final_stats=1 \
  -artifact_prefix="$artifacts/" "$corpus" 2>&1 | tail -25; exit "${PIPESTATUS[0]}"
