#!/usr/bin/env bash
# cli_expect.sh RC TEXT COMMAND...: COMMAND exits with exactly RC and prints TEXT (fixed string);
# when RC is not 0, TEXT must be on stderr and stderr must be one line (docs/pipeline.md).
want_rc=$1; text=$2; shift 2
err_file=$(mktemp)
out=$("$@" 2>"$err_file"); rc=$?
err=$(cat "$err_file"); rm -f "$err_file"
fail() { echo "FAIL: $*"; echo "stdout: $out"; echo "stderr: $err"; exit 1; }
[ "$rc" -eq "$want_rc" ] || fail "exit code $rc, expected $want_rc"
if [ "$want_rc" -eq 0 ]; then
  printf '%s\n%s' "$out" "$err" | grep -qF -- "$text" || fail "output lacks '$text'"
else
  [ "$(printf '%s\n' "$err" | wc -l)" -eq 1 ] || fail "stderr is not one line"
  printf '%s' "$err" | grep -qF -- "$text" || fail "stderr lacks '$text'"
fi
echo "ok"
