#!/bin/sh
# api_exports.sh LIB HEADER - the shared library exports exactly the
# functions the public header declares (marked TSB_API), nothing else.
set -eu
lib=$1 header=$2
tmp=${TMPDIR:-/tmp}/tsb_api.$$
trap 'rm -f "$tmp".*' EXIT
nm -D --defined-only "$lib" | awk '{print $NF}' | sort -u >"$tmp.exported"
sed -n 's/^TSB_API [^(]*[ *]\(tsb_[A-Za-z0-9_]*\)(.*/\1/p' "$header" | sort -u >"$tmp.declared"
n=$(wc -l <"$tmp.declared")
[ "$n" -ge 40 ] || { echo "api_exports: only $n declarations found in $header"; exit 1; }
if ! cmp -s "$tmp.exported" "$tmp.declared"; then
    echo "api_exports: exported (<) and declared (>) differ:"
    diff "$tmp.exported" "$tmp.declared" || true
    exit 1
fi
echo "api_exports: $n functions, exported = declared"
