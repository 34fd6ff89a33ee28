#!/usr/bin/env bash
# Long DEM runs (reference runs, closure columns) in restartable segments.
#
#   scripts/long_run.sh start CASE.toml ROOT [BIN]   start, or continue from the newest checkpoint
#   scripts/long_run.sh status ROOT                  where the run stands (t, segment, checkpoint)
#   scripts/long_run.sh stash ROOT FILE              copy the newest checkpoint to FILE (to commit it)
#   FOREGROUND=1 scripts/long_run.sh start ...         the same, waiting for the segment to end
#
# A run lives under ROOT (a stable path, e.g. /work/data/reference/NAME): each start writes a
# new segment ROOT/segNN (granrt refuses to write into an existing run directory), restarting from
# the newest checkpoint of the earlier segments, or from ROOT/../NAME.ckpt.h5 / the FILE given by
# GRANRT_RESTART when the machine is new. Every checkpoint carries the whole time series,
# space-time diagram and layer history, so the last segment's data.h5 holds the full run.
# The run is niced (19) and single-threaded (one thread each: two 1-thread runs give more
# throughput than one 2-thread run on a 2-core machine). BIN defaults to build/app/granrt.
set -euo pipefail
cmd=${1:?usage: long_run.sh start|status|stash ...}
shift

newest_checkpoint() {  # newest ckpt_*.h5 under ROOT (by step number in the name)
  local root=$1
  find "$root" -path '*/checkpoints/ckpt_*.h5' 2>/dev/null | awk -F/ '{print $NF" "$0}' | sort | tail -1 | cut -d' ' -f2
}

case "$cmd" in
  start)
    casefile=${1:?CASE.toml}
    root=${2:?ROOT}
    bin=${3:-build/app/granrt}
    mkdir -p "$root"
    ck=$(newest_checkpoint "$root")
    [ -z "$ck" ] && [ -n "${GRANRT_RESTART:-}" ] && ck=$GRANRT_RESTART
    n=$(find "$root" -maxdepth 1 -name 'seg*' -type d | wc -l)
    seg=$(printf '%s/seg%02d' "$root" $((n + 1)))
    # A copy of the binary: a rebuild while the run goes on must not change the code it restarts with.
    mkdir -p "$root/bin"
    cp -f "$bin" "$root/bin/granrt.new" && mv -f "$root/bin/granrt.new" "$root/bin/granrt"
    args=(dem "$casefile" --out "$seg" --set dem.threads=1)
    [ -n "$ck" ] && args+=(--restart "$ck")
    echo "$(date -Is) start $seg ${ck:+from $ck}" >> "$root/segments.log"
    if [ -n "${FOREGROUND:-}" ]; then  # a queue of runs (one after another) sets FOREGROUND=1
      OMP_NUM_THREADS=1 nice -n 19 "$root/bin/granrt" "${args[@]}" > "$seg.stdout" 2>&1 &
      echo "$!" > "$root/pid"
      wait "$!" || true
    else
      OMP_NUM_THREADS=1 nohup nice -n 19 "$root/bin/granrt" "${args[@]}" > "$seg.stdout" 2>&1 &
      echo "$!" > "$root/pid"
      echo "started $seg (pid $!)${ck:+ from $ck}"
    fi
    ;;
  status)
    root=${1:?ROOT}
    ck=$(newest_checkpoint "$root")
    last=$(find "$root" -maxdepth 1 -name 'seg*' -type d | sort | tail -1)
    alive=no
    [ -f "$root/pid" ] && kill -0 "$(cat "$root/pid")" 2>/dev/null && alive=yes
    echo "root $root; running: $alive; last segment: ${last:-none}; newest checkpoint: ${ck:-none}"
    [ -n "$last" ] && [ -f "$last/log.txt" ] && tail -2 "$last/log.txt"
    [ -n "$last" ] && [ -f "$last.stdout" ] && tail -c 300 "$last.stdout" | tr '\r' '\n' | tail -2
    ;;
  stash)
    root=${1:?ROOT}
    file=${2:?FILE}
    ck=$(newest_checkpoint "$root")
    [ -z "$ck" ] && { echo "no checkpoint under $root" >&2; exit 1; }
    cp -f "$ck" "$file.tmp" && mv -f "$file.tmp" "$file"
    echo "stashed $ck -> $file"
    ;;
  *)
    echo "usage: long_run.sh start CASE ROOT [BIN] | status ROOT | stash ROOT FILE" >&2
    exit 2
    ;;
esac
