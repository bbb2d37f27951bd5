#!/usr/bin/env bash
# limner-play info / validate on the golden pack and on damaged copies: exit codes and messages.
# usage: cli_test.sh LIMNER_PLAY GOLDEN_DIR SCRATCH_DIR
set -u
play=$1 golden=$2 scratch=$3
rm -rf "$scratch" && mkdir -p "$scratch"
failures=0

# expect CODE PATTERN COMMAND...: the command exits with CODE and its output matches PATTERN.
expect() {
  local code=$1 pattern=$2
  shift 2
  "$@" >"$scratch/out" 2>&1
  local rc=$?
  if [ "$rc" -ne "$code" ] || ! grep -qE -- "$pattern" "$scratch/out"; then
    echo "FAIL (exit $rc, wanted $code, pattern '$pattern'): $*"
    head -c 2000 "$scratch/out"
    failures=$((failures + 1))
  else
    echo "ok   exit $rc: $*"
  fi
}

g=$golden/golden_v1_0.limner
expect 0 'sound \(format 1\.0, 7 sections' "$play" validate "$g"
expect 0 '"valid": true' "$play" validate --json "$g"
expect 0 'OBJS .* struct' "$play" info "$g"
expect 0 'neighbouring faces match' "$play" info "$g"
expect 0 '"name": "left"' "$play" info --json "$g"
expect 0 '"-x": 1' "$play" info --json "$g"
expect 0 '"tool": "make_golden"' "$play" info --json "$g"
expect 0 '"kind": "FUTR"' "$play" info --json "$golden/future_v1_1.limner"
expect 0 'sound' "$play" validate "$golden/future_v1_1.limner"

expect 3 'io_error' "$play" validate "$scratch/missing.limner"
expect 3 '"error": "io_error"' "$play" validate --json "$scratch/missing.limner"
expect 3 'io_error' "$play" info "$scratch/missing.limner"

cp "$g" "$scratch/payload.limner"
printf '\x55' | dd of="$scratch/payload.limner" bs=1 seek=400 conv=notrunc status=none  # inside SVOL
expect 4 'checksum_mismatch: .*section 1 \(SVOL id 0.*byte 320' "$play" validate "$scratch/payload.limner"
expect 4 '"error": "checksum_mismatch"' "$play" validate --json "$scratch/payload.limner"

head -c 5000 "$g" >"$scratch/truncated.limner"
expect 4 'truncated' "$play" validate "$scratch/truncated.limner"
expect 4 'truncated' "$play" info "$scratch/truncated.limner"

cp "$g" "$scratch/table.limner"
printf '\x01' | dd of="$scratch/table.limner" bs=1 seek=12200 conv=notrunc status=none  # in the table
expect 4 'checksum_mismatch: .*table' "$play" validate "$scratch/table.limner"

echo "just some text" >"$scratch/text.limner"
expect 4 'not_a_pack' "$play" validate "$scratch/text.limner"

expect 5 'pack format 2\.0 is newer than this reader \(1\.[0-9]+\)' "$play" validate "$golden/future_v2_0.limner"
expect 5 'unsupported_feature' "$play" validate "$golden/future_feature.limner"
expect 5 '"error": "unsupported_version"' "$play" info --json "$golden/future_v2_0.limner"

if [ "$failures" -ne 0 ]; then
  echo "$failures CLI check(s) failed"
  exit 1
fi
echo "all CLI checks passed"
