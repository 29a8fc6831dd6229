#!/usr/bin/env bash
# continue.sh RUN_DIR TOTAL_GENERATIONS OVERRIDES...: continue a long run in chunks of $CHUNK
# (default 100) generations, each ending with the candidate selection and a post-evaluation in
# the run's log (run.post_evaluations). Run it from the checkout, with its python on PATH or
# as $PYTHON; start or continue with the overrides the run was started with.
set -u
run=$1; total=$2; shift 2
chunk=${CHUNK:-100}
python=${PYTHON:-python}
done_generations() {  # generations already run: the checkpoint's last generation index + 1
    "$python" -c "import sys; from farsa.runs import checkpoint; print(checkpoint.load(sys.argv[1])['generation'] + 1)" \
        "$run" 2>/dev/null || echo 0
}
while :; do
    done=$(done_generations)
    [ "$done" -ge "$total" ] && break
    next=$(( (done / chunk + 1) * chunk )); [ "$next" -gt "$total" ] && next=$total
    resume=false; [ -f "$run/checkpoint.npz" ] && resume=true
    echo "$(date -u +%FT%TZ) generations $done -> $next"
    "$python" -m farsa "$@" algorithm.generations=$next resume=$resume hydra.run.dir="$run" || exit $?
done
