#!/usr/bin/env sh
# A narrow (3 m) centre line made from a real one: the EPFL CSV's rows with both widths set to
# 1.5 m. The project never sees it as data: the tests and the benchmark make it when they run.
#   make_narrow_track.sh IN_CENTRE_LINE.csv OUT.csv
set -eu
awk -F, 'BEGIN { OFS = "," } /^#/ || /^x/ { print; next } { print $1, $2, 1.5, 1.5 }' "$1" >"$2"
