#!/usr/bin/env bash
# Side-by-side benchmark of stride's native fuzzy engine against fuzzylite 6.0 C++ (Debian's
# `fuzzylite` package, its own `fuzzylite benchmark` mode) on the same inputs.
#
#   scripts/bench-fuzzy.sh [ENGINE.fll]      (default: ../shared/fuzzy-reference/nav_bench.fll)
#
# Environment: ROWS (10000 inputs), ROUNDS (5 alternating rounds), FUZZYLITE_RUNS (3 passes over
# the inputs per round), STRIDE_RUNS (50 passes per round). The inputs are generated
# deterministically (`stride fuzzy inputs`) into a temporary directory and removed afterwards.
# Prints each round and the medians; the machine is shared, so compare medians and the ratio.
set -euo pipefail

root="$(cd "$(dirname "$0")/.." && pwd)"
engine="${1:-$root/../shared/fuzzy-reference/nav_bench.fll}"
rows="${ROWS:-10000}"
rounds="${ROUNDS:-5}"
fuzzylite_runs="${FUZZYLITE_RUNS:-3}"
stride_runs="${STRIDE_RUNS:-50}"

if ! command -v fuzzylite >/dev/null; then
    echo "bench-fuzzy: needs the fuzzylite 6 command line (apt-get install fuzzylite)" >&2
    exit 1
fi
[ -f "$engine" ] || { echo "bench-fuzzy: no engine at $engine" >&2; exit 1; }

(cd "$root/rust-core" && cargo build --release -q -p stride-cli)
stride="$root/rust-core/target/release/stride"

tmp="$(mktemp -d)"
trap 'rm -rf "$tmp"' EXIT
"$stride" fuzzy inputs "$engine" --count "$rows" --fld >"$tmp/inputs.fld"

for round in $(seq "$rounds"); do
    # fuzzylite benchmark prints a TSV header and one row: ... evaluations ... units sum(t)
    # mean(t) ...; mean(t) is the nanoseconds of one pass over all inputs. Without expected
    # outputs in the FLD the error columns are left out of the row, so read mean(t) as the
    # second field after the units.
    fl=$(fuzzylite benchmark "$engine" "$tmp/inputs.fld" "$fuzzylite_runs" |
        awk -F'\t' 'NR==1 { for (i = 1; i <= NF; i++) col[$i] = i }
                    NR==2 { for (i = 1; i <= NF; i++) if ($i == "nanoseconds") u = i
                            printf "%.1f", $(u + 2) / $col["evaluations"] }')
    ours=$("$stride" fuzzy bench "$engine" "$tmp/inputs.fld" --runs "$stride_runs" --json |
        python3 -c 'import json, sys; print("%.1f" % json.load(sys.stdin)["ns_per_evaluation"])')
    echo "round $round: fuzzylite ${fl} ns/eval, stride ${ours} ns/eval"
done | tee "$tmp/rounds.txt"

python3 - "$tmp/rounds.txt" "$rows" <<'PY'
import re, statistics, sys
rounds = [tuple(map(float, re.findall(r"([0-9.]+) ns/eval", line))) for line in open(sys.argv[1])]
fl = statistics.median(r[0] for r in rounds)
ours = statistics.median(r[1] for r in rounds)
ratios = statistics.median(r[0] / r[1] for r in rounds)
print(f"median over {len(rounds)} rounds, {sys.argv[2]} inputs: fuzzylite {fl:.0f} ns/eval, "
      f"stride {ours:.0f} ns/eval, fuzzylite/stride {fl / ours:.1f}x (median of per-round ratios {ratios:.1f}x)")
PY
