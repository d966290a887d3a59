#!/bin/sh
# Two builds of demlab against each other, byte for byte on the many-body
# engine's output files: for a change meant to leave every bit as it was (a
# faster pass over the same operations). Each scene runs with both binaries
# under verlet and se, on one and two threads; every output file must be
# identical (trajectory.csv, energy.csv, events.csv and episodes.csv where
# written, the VTK frames), and summary.json without its "cost" and
# "output" blocks; verlet also with the bodies sorted in memory every 200
# steps. (A resumed run against an uninterrupted one is
# tests/cli/resume_after_kill.py.)
#
#   scripts/engine_bits.sh OLD/demlab NEW/demlab [work folder]
#
# Scenes: the frictional ones of scripts/friction_kernel_bits.sh (the
# periodic polydisperse gas and its first 60 bodies, the settled bed with
# friction dropped as 2000 spheres, the pile without rolling friction), the
# pile with rolling friction (the scalar loop) and the frictionless settled
# bed, each a short run sampled every few hundred steps.
set -eu
old=$1
new=$2
work=${3:-out/engine-bits}
root=$(cd "$(dirname "$0")/.." && pwd)
mkdir -p "$work"

sed -e 's/^count = 10000/count = 2000/' -e 's/^end_time = 0.5/end_time = 0.02/' \
    -e 's/^sample_interval = 0.05/sample_interval = 0.003/' -e 's/0.04, 0.04, 0.14/0.04, 0.04, 0.03/' \
    "$root/data/scenes/settled_bed.toml" > "$work/bed.toml"
sed -e 's/^a = 0.07494953070065939/a = 0.07494953070065939\nmu = 0.5\ntangential = "mindlin"\nkt_ratio = 0.8235\ntangential_damping = 0.3/' \
    "$work/bed.toml" > "$work/bed_friction.toml"
sed -e 's/^count = 80/count = 60/' "$root/tests/data/many/small_gas_friction.toml" \
    > "$work/small_gas_friction_60.toml"
sed -e 's/^end_time = 0.8/end_time = 0.05/' -e 's/^sample_interval = 0.05/sample_interval = 0.01/' \
    "$root/data/scenes/pile.toml" > "$work/pile_rolling.toml"
sed -e 's/^rolling_friction = 0.2/rolling_friction = 0.0/' "$work/pile_rolling.toml" \
    > "$work/pile_sliding.toml"

same() { # folder A, folder B: every file but summary.json identical, and summary.json but its cost
    status=0
    if [ "$(cd "$1" && find . -type f | sort)" != "$(cd "$2" && find . -type f | sort)" ]; then
        echo "DIFFER: the files of $1 and $2"; status=1
    fi
    for f in "$1"/* "$1"/particles/*; do
        [ -e "$f" ] || continue
        [ -d "$f" ] && continue
        b=${f#"$1"/}
        [ "$b" = summary.json ] && continue
        if ! cmp -s "$f" "$2/$b"; then echo "DIFFER: $2/$b"; status=1; fi
    done
    strip='import json,sys; d=json.load(open(sys.argv[1])); d.pop("cost",None); d.pop("output",None); print(json.dumps(d,sort_keys=True))'
    if [ "$(python3 -c "$strip" "$1/summary.json")" != "$(python3 -c "$strip" "$2/summary.json")" ]; then
        echo "DIFFER: $2/summary.json (beyond cost)"; status=1
    fi
    return $status
}

all=0
for scene in "$root/tests/data/many/small_gas_friction.toml" "$work/small_gas_friction_60.toml" \
             "$work/bed.toml" "$work/bed_friction.toml" "$work/pile_sliding.toml" \
             "$work/pile_rolling.toml"; do
    name=$(basename "$scene" .toml)
    # verlet and se on one and two threads, and verlet with the bodies sorted
    # in memory every 200 steps (the permutation of every per-body record)
    for run in verlet:1 verlet:2 se:1 se:2 verlet:1:200; do
        method=${run%%:*} rest=${run#*:}
        threads=${rest%%:*} sort=0
        [ "$rest" != "$threads" ] && sort=${rest#*:}
        tag=$method-$threads-$sort
        for side in old new; do
            exe=$old
            [ $side = new ] && exe=$new
            "$exe" run "$scene" --method "$method" --dt 2e-6 --threads "$threads" \
                --sort-every "$sort" --trajectory csv --vtk -o "$work/$name-$tag-$side" > /dev/null
        done
        same "$work/$name-$tag-old" "$work/$name-$tag-new" || all=1
    done
    echo "$name: compared"
done
[ $all = 0 ] && echo "all identical"
exit $all
