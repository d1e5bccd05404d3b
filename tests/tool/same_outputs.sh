#!/bin/sh
# same_outputs.sh TSBRDF SUMS [--write] - the program writes the same bytes
# as the build these checksums were taken from (tests/tool/same_outputs.sums,
# made by the build before the layers of issue 9: 4752571), for bake,
# lobes, slice, eval, albedo and plot on a few materials. A change that
# means to change an output updates the sums in the same commit and says why
# (--write makes them anew). Renewed since: the four bakes, when bins that
# straddle the horizon became the mean over their part above it (issue 13;
# `--horizon points` gives the bytes before); albedo_al.txt, when the careful
# path and the sampler came to share one normalization (tsb_unit_vector:
# sqrt of the sum of squares in range, hypot beyond), which moved psi = 85
# by one ulp (0.79165158710434202 -> ...191; its quadrature error is 1.3e-5).
set -eu
tsbrdf=$1 sums=$2 mode=${3:-check}
dir=$(mktemp -d "${TMPDIR:-/tmp}/tsb_same.XXXXXX")
trap 'rm -rf "$dir"' EXIT
run() { # NAME ARGS...: a file output (-o NAME) or standard output
    name=$1; shift
    case "$*" in
    *" -o"*) "$tsbrdf" "$@" -q >/dev/null ;;
    *) "$tsbrdf" "$@" <"$dir/pairs" >"$dir/$name" ;;
    esac
}
cd "$dir"
printf '%s\n' '45 10 0' '30 60 180' '89.9 89.9 0' '0 0 0' '60 50 20' '10 80 170' \
    '75 60 0' '75 80 0' '89.999999 89.9999 0.5' '20 90 0' >pairs
run bake_al.binary bake -o bake_al.binary
run bake_gold.binary bake --material gold --effects fresnel,masking -o bake_gold.binary
run bake_mgo_ss2.binary bake --material paper-mgo --supersample 2 --sample centre -o bake_mgo_ss2.binary
run bake_edge.binary bake --material copper --sample edge --c 0.2 -o bake_edge.binary
# the rule before issue 13: the same bytes as the build before it
run points_al.binary bake --horizon points -o points_al.binary
run points_gold.binary bake --material gold --effects fresnel,masking --horizon points -o points_gold.binary
run points_mgo_ss2.binary bake --material paper-mgo --supersample 2 --horizon points -o points_mgo_ss2.binary
run points_edge.binary bake --material copper --sample edge --c 0.2 --horizon points -o points_edge.binary
run lobes_al.exr lobes --psi 0,30,60,89 --size 64 -o lobes_al.exr
run lobes_gold.exr lobes --material gold --psi 45 --size 48 --compression zip -o lobes_gold.exr
run lobes_half.exr lobes --material silver --psi 10,80 --size 32 --half --effects none --ks 0.5 -o lobes_half.exr
run slice_al.exr slice --phi-d 0,90,180 --size 64x48 -o slice_al.exr
run slice_mgo.exr slice --material paper-mgo --phi-d 45 --square-theta-h --size 32 -o slice_mgo.exr
run eval_al.txt eval
run eval_gold.txt eval --material gold --path paper
run eval_ratio.txt eval --ratio --material paper-fig8
run albedo_al.txt albedo --psi 0,30,60,85
run albedo_mgo.txt albedo --material paper-mgo --psi 10,89
run plot_ratio.svg plot --figure ratio --material paper-fig8 -o plot_ratio.svg
run plot_goc.svg plot --figure g-over-cos --phi 0,45 --psi 60 -o plot_goc.svg
run plot_rho.svg plot --figure rho --material gold --channel G -o plot_rho.svg
if [ "$mode" = --write ]; then
    rm pairs
    sha256sum -- * >"$sums"
    echo "same_outputs: wrote $(wc -l <"$sums") sums to $sums"
    exit 0
fi
n=$(wc -l <"$sums")
[ "$n" -ge 21 ] || { echo "same_outputs: $sums has only $n sums"; exit 1; }
sha256sum -c --quiet "$sums" || { echo "same_outputs: outputs differ from $sums"; exit 1; }
echo "same_outputs: $n outputs byte-identical to $sums"
