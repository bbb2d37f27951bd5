#!/usr/bin/env bash
# expect_failure.sh OUTPUT EXPECTED_TEXT COMMAND...
# Passes when COMMAND exits non-zero (not by a signal), prints exactly one line on stderr that
# contains EXPECTED_TEXT, and leaves neither OUTPUT nor a temporary beside it.
out=$1; expected=$2; shift 2
err=$("$@" 2>&1 >/dev/null); rc=$?
fail() { echo "FAIL: $*"; echo "stderr: $err"; exit 1; }
[ "$rc" -ne 0 ] || fail "exit code 0"
[ "$rc" -lt 128 ] || fail "killed by a signal (rc $rc)"
[ "$(printf '%s\n' "$err" | wc -l)" -eq 1 ] || fail "stderr is not one line"
printf '%s' "$err" | grep -qF -- "$expected" || fail "stderr lacks '$expected'"
[ ! -e "$out" ] || fail "output $out exists"
dir=$(dirname "$out")
if [ -d "$dir" ] && ls -a "$dir" | grep -q '\.tmp'; then fail "temporary left in $dir"; fi
echo "ok: $err"
