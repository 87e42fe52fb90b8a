#!/usr/bin/env bash
# Runs every libFuzzer target (built by `make fuzz` into BUILD/fuzz) for SECONDS each, on a
# corpus kept in BUILD/fuzz/corpus/NAME, seeded from the target's seeds, its regressions and —
# when scripts/fetch-test-models.sh has filled it — the model cache, with the target's
# dictionary (fuzz/dict/NAME.dict) where it has one. Prints, per target, the executions, their
# rate and the coverage (libFuzzer's `cov:` edges and `ft:` features).
# A crash leaves its input in BUILD/fuzz/crashes/NAME-*; fix it, then keep the input in
# fuzz/regressions/NAME/ (the ordinary build replays those: ctest -R Fuzz).
# FUZZ_SEED=N fixes libFuzzer's random seed (CI uses 1; 0, the default, picks one).
# FUZZ_PARALLEL=N runs N targets at a time (default 1; make fuzz-long uses one per core).
# Usage: scripts/fuzz.sh BUILD SECONDS [NAME...]
set -uo pipefail

build=${1:?usage: scripts/fuzz.sh BUILD SECONDS [NAME...]}
seconds=${2:?usage: scripts/fuzz.sh BUILD SECONDS [NAME...]}
shift 2
names=("$@")
((${#names[@]})) || names=(scene render grammar obj gltf ply stl texture)
models=${SHADELAB_MODELS:-.cache/models}
parallel=${FUZZ_PARALLEL:-1}
source_dir=$(cd "$(dirname "$0")/.." && pwd)
dir="$build/fuzz"
mkdir -p "$dir/crashes"

# One target: its run, then its line of the table in $dir/NAME.result; the exit status is 0
# when it found nothing.
run() {
    local name=$1 exe="$dir/fuzz_$1" corpus="$dir/corpus/$1" ext='' extra=() dirs=() dict=() seeds=()
    [[ -x $exe ]] || { echo "fuzz: $exe not built (make fuzz)" >&2; return 1; }
    mkdir -p "$corpus"
    mapfile -t seeds < "$dir/$name.seeds"
    case $name in
        obj) ext='obj' ;; gltf) ext='gltf|glb' ;; ply) ext='ply' ;; stl) ext='stl' ;; texture) ext='png|jpe?g' ;; *) ext='' ;;
    esac
    if [[ -n $ext && -d $models ]]; then  # small model files as more seeds (≤ 256 KiB each)
        mkdir -p "$dir/seeds-$name"
        find "$models" -type f -size -256k | grep -Ei "\.($ext)\$" | while read -r f; do
            cp -f "$f" "$dir/seeds-$name/$(echo "$f" | md5sum | cut -c1-12)-$(basename "$f")"; done
        extra=("$dir/seeds-$name")
    fi
    for s in "${seeds[@]}" "${extra[@]}"; do [[ -n $s && -d $s ]] && dirs+=("$s"); done
    [[ -f $source_dir/fuzz/dict/$name.dict ]] && dict=(-dict="$source_dir/fuzz/dict/$name.dict")
    local log="$dir/$name.log"
    # -rss_limit_mb: the loaders' limits keep memory bounded; -timeout: no input may hang.
    "$exe" -max_total_time="$seconds" -seed="${FUZZ_SEED:-0}" -timeout=10 -rss_limit_mb=3072 -max_len=65536 -print_final_stats=1 \
        "${dict[@]}" -artifact_prefix="$dir/crashes/$name-" "$corpus" "${dirs[@]}" > "$log" 2>&1
    local rc=$? execs rate cov ft result
    execs=$(grep -o 'stat::number_of_executed_units: *[0-9]*' "$log" | grep -o '[0-9]*$' | tail -1)
    rate=$(grep -o 'stat::average_exec_per_sec: *[0-9]*' "$log" | grep -o '[0-9]*$' | tail -1)
    cov=$(grep -o 'cov: [0-9]*' "$log" | tail -1 | grep -o '[0-9]*')
    ft=$(grep -o 'ft: [0-9]*' "$log" | tail -1 | grep -o '[0-9]*')
    if ((rc == 0)); then result=clean; else result="FAILED (rc $rc; $log; inputs in $dir/crashes/)"; fi
    printf '%-8s %8s %12s %10s %8s %8s %s\n' "$name" "$seconds" "${execs:-?}" "${rate:-?}" "${cov:-?}" "${ft:-?}" "$result" > "$dir/$name.result"
    return $rc
}

status=0
printf '%-8s %8s %12s %10s %8s %8s %s\n' target seconds executions exec/s cov ft result
pending=()
for name in "${names[@]}"; do
    rm -f "$dir/$name.result"
    run "$name" &
    pending+=($!)
    if ((${#pending[@]} >= parallel)); then
        wait "${pending[0]}" || status=1
        pending=("${pending[@]:1}")
    fi
done
for p in "${pending[@]}"; do wait "$p" || status=1; done
for name in "${names[@]}"; do cat "$dir/$name.result" 2>/dev/null || { echo "$name: no result"; status=1; }; done
exit $status
