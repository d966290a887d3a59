#!/bin/sh
# The frictional pair loop's vector kernel against the scalar loop, byte for
# byte on a run's output files (dem/granular_friction_simd.hpp): each scene
# runs with DEMLAB_FRICTION_KERNEL=scalar on one thread and with avx2 (and
# avx512, where the CPU has AVX-512 F) on one and two threads; every file but summary.json (which holds wall times) must
# be identical (trajectory.csv, energy.csv, events.csv and episodes.csv where
# written, the VTK frames), and summary.json without its "cost" block.
#
#   scripts/friction_kernel_bits.sh [build/release/demlab] [work folder]
#
# Scenes: tests/data/many/small_gas_friction.toml (periodic, polydisperse, no
# gravity) and its first 60 bodies, the settled bed with friction (2000 spheres dropped in a block onto the
# floor and coming to rest, both end rules), and the pile without rolling
# friction (materials; rolling friction sends a run to the scalar loop).
set -eu
exe=${1:-build/release/demlab}
work=${2:-out/friction-kernel-bits}
root=$(cd "$(dirname "$0")/.." && pwd)
mkdir -p "$work"

sed -e 's/^count = 10000/count = 2000/' -e 's/^end_time = 0.5/end_time = 0.05/' \
    -e 's/^sample_interval = 0.05/sample_interval = 0.01/' -e 's/0.04, 0.04, 0.14/0.04, 0.04, 0.03/' \
    -e 's/^a = 0.07494953070065939/a = 0.07494953070065939\nmu = 0.5\ntangential = "mindlin"\nkt_ratio = 0.8235\ntangential_damping = 0.3/' \
    "$root/data/scenes/settled_bed.toml" > "$work/bed_friction.toml"
sed -e 's/^law = "tsuji"/law = "tsuji"\nend = "force"/' "$work/bed_friction.toml" \
    > "$work/bed_friction_force.toml"
sed -e 's/^count = 80/count = 60/' "$root/tests/data/many/small_gas_friction.toml" \
    > "$work/small_gas_friction_60.toml" # up to 64 bodies: events.csv, episodes.csv
sed -e 's/^rolling_friction = 0.2/rolling_friction = 0.0/' -e 's/^end_time = 0.8/end_time = 0.1/' \
    "$root/data/scenes/pile.toml" > "$work/pile_sliding.toml"

runs="avx2:1 avx2:2"
grep -qw avx512f /proc/cpuinfo 2>/dev/null && runs="$runs avx512:1 avx512:2"
status=0
for scene in "$root/tests/data/many/small_gas_friction.toml" "$work/small_gas_friction_60.toml" \
             "$work/bed_friction.toml" \
             "$work/bed_friction_force.toml" "$work/pile_sliding.toml"; do
    name=$(basename "$scene" .toml)
    for run in scalar:1 $runs; do
        kernel=${run%:*} threads=${run#*:}
        DEMLAB_FRICTION_KERNEL=$kernel "$exe" run "$scene" --method verlet --dt 2e-6 \
            --threads "$threads" --trajectory csv --vtk -o "$work/$name-$kernel-$threads" > /dev/null
    done
    ref="$work/$name-scalar-1"
    for run in $runs; do
        other="$work/$name-${run%:*}-${run#*:}"
        for f in "$ref"/* "$ref"/particles/*; do
            b=${f#"$ref"/}
            [ -d "$f" ] && continue
            [ "$b" = summary.json ] && continue
            if ! cmp -s "$f" "$other/$b"; then echo "DIFFER: $other/$b"; status=1; fi
        done
        strip='import json,sys; d=json.load(open(sys.argv[1])); d.pop("cost",None); print(json.dumps(d,sort_keys=True))'
        if [ "$(python3 -c "$strip" "$ref/summary.json")" != "$(python3 -c "$strip" "$other/summary.json")" ]; then
            echo "DIFFER: $other/summary.json (beyond cost)"; status=1
        fi
    done
    echo "$name: $(ls "$ref" | tr '\n' ' ')compared"
done
[ $status = 0 ] && echo "all identical"
exit $status
