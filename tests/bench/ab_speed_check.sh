#!/bin/sh
# ab_speed_check.sh AB_SPEED LIB: runs ab_speed on a few pairs with LIB as
# both A and B, and fails unless it prints its ten rows with the same
# checksum from A and from B (the same library gives the same answers).
set -eu
out=$("$1" "$2" "$2" 2000 3)
printf '%s\n' "$out"
printf '%s\n' "$out" | awk '
    NR > 2 { rows++; a = $(NF - 1); sub(",", "", a); if (a != $NF) bad++ }
    END { if (rows != 10 || bad) { print "ab_speed_check: " rows " rows, " bad + 0 " differ"; exit 1 } }'
