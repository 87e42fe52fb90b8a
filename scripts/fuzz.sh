#!/usr/bin/env bash
# Runs every libFuzzer target (built by `make fuzz` into BUILD/fuzz) for SECONDS each, on a
# corpus kept in BUILD/fuzz/corpus/NAME, seeded from the target's seeds, its regressions and —
# when scripts/fetch-test-models.sh has filled it — the model cache. Prints, per target, the
# executions, their rate and the coverage (libFuzzer's `cov:` edges and `ft:` features).
# A crash leaves its input in BUILD/fuzz/crashes/NAME-*; fix it, then keep the input in
# fuzz/regressions/NAME/ (the ordinary build replays those: ctest -R Fuzz).
# FUZZ_SEED=N fixes libFuzzer's random seed (CI uses 1; 0, the default, picks one).
# Usage: scripts/fuzz.sh BUILD SECONDS [NAME...]
set -uo pipefail

build=${1:?usage: scripts/fuzz.sh BUILD SECONDS [NAME...]}
seconds=${2:?usage: scripts/fuzz.sh BUILD SECONDS [NAME...]}
shift 2
names=("$@")
((${#names[@]})) || names=(scene render obj gltf ply stl texture)
models=${SHADELAB_MODELS:-.cache/models}
dir="$build/fuzz"
mkdir -p "$dir/crashes"
status=0
printf '%-8s %12s %10s %8s %8s %s\n' target executions exec/s cov ft result
for name in "${names[@]}"; do
    exe="$dir/fuzz_$name"
    [[ -x $exe ]] || { echo "fuzz: $exe not built (make fuzz)" >&2; exit 1; }
    corpus="$dir/corpus/$name"
    mkdir -p "$corpus"
    mapfile -t seeds < "$dir/$name.seeds"
    extra=()
    case $name in
        obj) ext='obj' ;; gltf) ext='gltf|glb' ;; ply) ext='ply' ;; stl) ext='stl' ;; texture) ext='png|jpe?g' ;; *) ext='' ;;
    esac
    if [[ -n $ext && -d $models ]]; then  # small model files as more seeds (≤ 256 KiB each)
        mkdir -p "$dir/seeds-$name"
        find "$models" -type f -size -256k | grep -Ei "\.($ext)\$" | while read -r f; do
            cp -f "$f" "$dir/seeds-$name/$(echo "$f" | md5sum | cut -c1-12)-$(basename "$f")"; done
        extra=("$dir/seeds-$name")
    fi
    dirs=()
    for s in "${seeds[@]}" "${extra[@]}"; do [[ -n $s && -d $s ]] && dirs+=("$s"); done
    log="$dir/$name.log"
    # -rss_limit_mb: the loaders' limits keep memory bounded; -timeout: no input may hang.
    "$exe" -max_total_time="$seconds" -seed="${FUZZ_SEED:-0}" -timeout=10 -rss_limit_mb=3072 -max_len=65536 -print_final_stats=1 \
        -artifact_prefix="$dir/crashes/$name-" "$corpus" "${dirs[@]}" > "$log" 2>&1
    rc=$?
    execs=$(grep -o 'stat::number_of_executed_units: *[0-9]*' "$log" | grep -o '[0-9]*$' | tail -1)
    rate=$(grep -o 'stat::average_exec_per_sec: *[0-9]*' "$log" | grep -o '[0-9]*$' | tail -1)
    cov=$(grep -o 'cov: [0-9]*' "$log" | tail -1 | grep -o '[0-9]*')
    ft=$(grep -o 'ft: [0-9]*' "$log" | tail -1 | grep -o '[0-9]*')
    if ((rc == 0)); then result=clean; else result="FAILED (rc $rc; $log; inputs in $dir/crashes/)"; status=1; fi
    printf '%-8s %12s %10s %8s %8s %s\n' "$name" "${execs:-?}" "${rate:-?}" "${cov:-?}" "${ft:-?}" "$result"
done
exit $status
