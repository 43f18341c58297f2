#!/bin/sh
# aerie-gs --record and `aerie log` on a real database; bad input gives one clear error, a
# non-zero exit, and leaves files alone. Usage: log_cli.sh AERIE AERIE_GS SCRATCH_DIR
set -u
aerie=$1 gs=$2 dir=$3
rm -rf "$dir" && mkdir -p "$dir" || exit 1
fail() { echo "FAIL: $*"; exit 1; }

# The ground station's own key and a fleet file naming it (aerie keygen).
"$(dirname "$0")/../fleet_keys.sh" "$aerie" "$dir" - gs || fail "aerie keygen"
"$gs" --key "$dir/gs.key" --fleet "$dir/fleet.yaml" --http off --bus memq:// --record "$dir/t.db" \
  --duration 1.5 >/dev/null 2>&1 || fail "aerie-gs --record"
out=$("$aerie" log list "$dir/t.db") || fail "log list"
echo "$out"
echo "$out" | grep -Eq '^ +1 +aerie-gs .* [1-9][0-9]* +1 ' || fail "list: flight 1 with messages and 1 event"
out=$("$aerie" log summary "$dir/t.db" --flight 1) || fail "log summary"
echo "$out"
echo "$out" | grep -q 'AERIE_HEARTBEAT' || fail "summary: heartbeat channel"
echo "$out" | grep -q '1000 ' || fail "summary: sender 1000"
echo "$out" | grep -q 'gs_started' || fail "summary: event"
"$aerie" log export "$dir/t.db" --flight 1 "$dir/f1.lcmlog" || fail "log export"
test -s "$dir/f1.lcmlog" || fail "export wrote nothing"

# Unknown flight: exit 2, named, nothing written.
err=$("$aerie" log export "$dir/t.db" --flight 9 "$dir/f9.lcmlog" 2>&1); rc=$?
echo "$err"
test $rc -eq 2 || fail "unknown flight exit $rc"
echo "$err" | grep -q 'no flight 9' || fail "unknown flight message"
test ! -e "$dir/f9.lcmlog" && test ! -e "$dir/f9.lcmlog.tmp" || fail "unknown flight wrote a file"
err=$("$aerie" log replay "$dir/t.db" --flight 9 --bus memq:// 2>&1); rc=$?
test $rc -eq 2 && echo "$err" | grep -q 'no flight 9' || fail "replay unknown flight: $rc $err"

# Corrupt file: exit 2, named, unchanged.
head -c 8192 /dev/urandom > "$dir/corrupt.db"
cp "$dir/corrupt.db" "$dir/corrupt.orig"
err=$("$aerie" log list "$dir/corrupt.db" 2>&1); rc=$?
echo "$err"
test $rc -eq 2 && echo "$err" | grep -q "corrupt.db" || fail "corrupt file: $rc"
err=$("$gs" --key "$dir/gs.key" --fleet "$dir/fleet.yaml" --http off --bus memq:// --record "$dir/corrupt.db" --duration 0.2 2>&1); rc=$?
echo "$err"
test $rc -eq 1 && echo "$err" | grep -q "corrupt.db.*not a database" || fail "gs on corrupt file: $rc"
cmp -s "$dir/corrupt.db" "$dir/corrupt.orig" || fail "corrupt file was changed"

# Missing file and unwritable path.
err=$("$aerie" log summary "$dir/missing.db" 2>&1); rc=$?
test $rc -eq 2 && echo "$err" | grep -q "missing.db': no such file" || fail "missing: $rc $err"
test ! -e "$dir/missing.db" || fail "reading created the file"
err=$("$gs" --key "$dir/gs.key" --fleet "$dir/fleet.yaml" --http off --bus memq:// --record /no/such/dir/t.db --duration 0.2 2>&1); rc=$?
echo "$err"
test $rc -eq 1 && echo "$err" | grep -q "/no/such/dir/t.db" || fail "unwritable: $rc"
rm -rf "$dir"
echo PASS
