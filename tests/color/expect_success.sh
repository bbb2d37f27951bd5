#!/usr/bin/env bash
# expect_success.sh PREFIX COMMAND...: COMMAND succeeds and writes PREFIX.nii.gz, .json, .svg.
prefix=$1; shift
"$@" || { echo "FAIL: exit $?"; exit 1; }
for ext in nii.gz json svg; do
  [ -s "$prefix.$ext" ] || { echo "FAIL: $prefix.$ext missing or empty"; exit 1; }
done
grep -q '"source_to_example"' "$prefix.json" || { echo "FAIL: report lacks the mapping"; exit 1; }
grep -q '</svg>' "$prefix.svg" || { echo "FAIL: plot is not a complete SVG"; exit 1; }
# A gzip NIfTI-1 with datatype 128 (RGB24) at byte 70.
[ "$(gzip -dc "$prefix.nii.gz" | head -c 72 | tail -c 2 | od -An -tu2 | tr -d ' ')" = 128 ] || {
  echo "FAIL: output is not RGB24"; exit 1; }
echo ok
