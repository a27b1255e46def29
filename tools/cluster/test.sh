#!/bin/bash
# The cluster recipes of the README, run here with 4 shards on a small map: the Slurm array
# script with each task's environment as Slurm sets it, and the GNU parallel line; each
# merged map must equal the unsharded one point by point (exponents to 1e-11: the whole map
# warm-starts each trim from its neighbour, a shard's points start cold).
set -euo pipefail
cd "$(dirname "${BASH_SOURCE[0]}")/../.."
CLI=${FLOQUET_CLI:-$PWD/target/release/floquet-lab}
[ -x "$CLI" ] || { echo "tools/cluster/test.sh: $CLI missing (cargo build --release)" >&2; exit 1; }
MAP="--preset paper-5-blade --tol 1e-6 --param mu --from 0 --to 0.5 --points 8 --param2 th0 --from2 0 --to2 0.4 --points2 6"
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
# shellcheck disable=SC2086
"$CLI" study sweep $MAP --json > "$work/whole.json"
# Slurm: four array tasks, each with the variables Slurm gives it.
for i in 0 1 2 3; do
    SLURM_ARRAY_TASK_ID=$i SLURM_ARRAY_TASK_COUNT=4 FLOQUET="$CLI" MAP="$MAP" OUT="$work/slurm" bash tools/cluster/map.slurm
done
"$CLI" study merge "$work"/slurm/*.jsonl --json > "$work/slurm.json"
# GNU parallel: the README's line, with 4 shards.
mkdir -p "$work/parallel"
# shellcheck disable=SC2016
parallel -j 2 "$CLI study sweep $MAP --shard {}/4 > $work/parallel/{}.jsonl" ::: 0 1 2 3
"$CLI" study merge "$work"/parallel/*.jsonl --json > "$work/parallel.json"
python3 - "$work/whole.json" "$work/slurm.json" "$work/parallel.json" <<'PY'
import json, sys
whole = json.load(open(sys.argv[1]))
for name in sys.argv[2:]:
    got = json.load(open(name))
    assert len(got["points"]) == len(whole["points"]) == 48, (name, len(got["points"]))
    worst = 0.0
    for a, b in zip(whole["points"], got["points"]):
        assert a["index"] == b["index"] and a["values"] == b["values"], (name, a["index"])
        # The same set of exponents; five blades' repeated ones may come in another order.
        key = lambda e: (round(e["re"], 8), round(e["im"], 8))
        for x, y in zip(sorted(a["exponents"], key=key), sorted(b["exponents"], key=key)):
            worst = max(worst, abs(x["re"] - y["re"]), abs(x["im"] - y["im"]))
    assert worst < 1e-11, (name, worst)
    margins = [[(m is not None and m < 0) for m in row] for row in got["map"]]
    assert margins == [[(m is not None and m < 0) for m in row] for row in whole["map"]], name
    print(f"{name.rsplit('/', 1)[1]}: 48 points as the unsharded map, exponents within {worst:.1e}")
PY
