#!/bin/sh
# A save killed (SIGKILL) while it writes a large pack leaves the original valid and unchanged;
# what is left is the save's temporary file, never the pack.
#   views_kill_test.sh PLAY FIXTURE WORK
set -eu
PLAY=$1 FIXTURE=$2 WORK=$3
rm -rf "$WORK"
mkdir -p "$WORK"
PACK=$WORK/large.limner
"$FIXTURE" "$PACK" large
"$PLAY" views "$PACK" add first --camera 10,10 >/dev/null
before=$(sha256sum "$PACK" | cut -d' ' -f1)
inode=$(stat -c %i "$PACK")

"$PLAY" views "$PACK" rename first second >/dev/null &
pid=$!
tries=0
until ls "$PACK".tmp-* >/dev/null 2>&1; do  # the save has begun writing beside the pack
  if ! kill -0 "$pid" 2>/dev/null; then
    echo "FAIL: the save finished before it could be killed (make the pack larger)"
    exit 1
  fi
  tries=$((tries + 1))
  if [ "$tries" -gt 4000 ]; then
    kill -9 "$pid"
    echo "FAIL: no temporary file appeared"
    exit 1
  fi
  sleep 0.005
done
kill -9 "$pid"
status=0
wait "$pid" || status=$?
if [ "$status" -ne 137 ]; then
  echo "FAIL: the save was not killed (exit $status)"
  exit 1
fi

after=$(sha256sum "$PACK" | cut -d' ' -f1)
[ "$before" = "$after" ] || { echo "FAIL: the killed save changed the pack"; exit 1; }
[ "$(stat -c %i "$PACK")" = "$inode" ] || { echo "FAIL: the pack was replaced"; exit 1; }
"$PLAY" validate "$PACK" >/dev/null || { echo "FAIL: the pack no longer validates"; exit 1; }
"$PLAY" views "$PACK" list | grep -qx "first	volume" || { echo "FAIL: the view is not as before"; exit 1; }
temp=$(ls "$PACK".tmp-*)
echo "killed mid-save: pack unchanged; left $temp ($(stat -c %s "$temp") of $(stat -c %s "$PACK") bytes written)"
# A later save works beside the stale temporary file.
"$PLAY" views "$PACK" rename first second >/dev/null
"$PLAY" views "$PACK" list | grep -qx "second	volume" || { echo "FAIL: the save after the kill"; exit 1; }
"$PLAY" validate "$PACK" >/dev/null
echo "PASS"
