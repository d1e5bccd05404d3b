#!/bin/sh
# check_render_loop.sh PROGRAM - render_loop's two estimates of the albedo
# (BRDF sampling alone, and MIS with a uniform strategy through tsb_pdf)
# agree with tsb_albedo_deg within 4 standard errors (plus the quadrature's
# error), for a few presets and angles.
set -eu
prog=$1
status=0
for case in "paper-al 30" "gold 60" "paper-mgo 0" "silver 85"; do
    set -- $case
    out=$("$prog" "$1" "$2" 200000)
    echo "$1 psi $2:"; echo "$out"
    echo "$out" | awk '
        $1 == "albedo" { a = $2; e = $3 }
        $1 != "albedo" { v[$1] = $2; s[$1] = $3 }
        END {
            bad = 0
            for (k in v) {
                if (v[k] != v[k] || s[k] <= 0) { print "not a number: " k; bad = 1 }
                d = v[k] - a; if (d < 0) d = -d
                if (d > 4 * s[k] + 3 * e + 1e-9) { print k ": " v[k] " vs " a; bad = 1 }
            }
            exit bad
        }' || status=1
done
exit $status
