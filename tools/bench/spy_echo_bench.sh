#!/usr/bin/env bash
# `ptgraph spy echo --json` against Cyclone DDS's own C subscriber (tests/interop's
# cyclone_peer, idlc's C types) on the same small messages in the same run: a Fast DDS writer
# (tests/interop's fast_peer, reliable, keep-last 1000) sends N Detections on loopback as fast
# as it can. Cyclone's subscriber takes all N; spy echo prints what reaches it (a keep-last
# reader loses samples when the writer outruns it, and never slows the writer) and stops 2 s
# after the last. Each reader's time for 1 message (start-up and discovery) is subtracted from
# its time for N (and spy echo's 2 s), so the rate is the steady one. Figures, not assertions.
#
#   tools/bench/spy_echo_bench.sh [BUILD_DIR] [N]
set -euo pipefail
cd "$(dirname "$0")/../.."
build=${1:-build/release}
count=${2:-20000}
ptgraph=$build/tools/ptgraph/ptgraph
fast=$build/tests/interop/interop_fast_peer
cyclone=$build/tests/interop/interop_cyclone_peer
for program in "$ptgraph" "$fast" "$cyclone"; do
  [ -x "$program" ] || { echo "spy_echo_bench: $program not built (bash tools/build release)" >&2; exit 1; }
done
domain=71
out=$(mktemp)
trap 'rm -f "$out"' EXIT

# seconds READER N: wall time until READER has taken N samples from a fresh writer.
seconds() {
  local topic="bench/echo$RANDOM" start end
  start=$(date +%s%N)
  "$fast" writer detections $domain "$topic" "$2" 60000 >/dev/null &
  local writer=$!
  if [ "$1" = cyclone ]; then
    "$cyclone" reader detections $domain "$topic" "$2" 60000 >"$out"
  else
    if [ "$2" -eq 1 ]; then
      "$ptgraph" spy echo "$topic" --domain $domain --loopback --json -n 1 --wait 1.5 >"$out"
    else
      "$ptgraph" spy echo "$topic" --domain $domain --loopback --json --wait 1.5 --timeout 2 \
        >"$out" || true
      end_ns=$(($(date +%s%N) - 2000000000))
    fi
  fi
  end=${end_ns:-$(date +%s%N)}
  unset end_ns
  wait $writer || true
  echo "$(((end - start) / 1000)) $(wc -l <"$out")"
}

echo "spy_echo_bench: $count Detections (2-5 detections each) from a Fast DDS writer on loopback"
printf "  %-36s %8s %8s %10s %10s\n" reader "1 msg s" "N msg s" received "msg/s"
declare -A rate
for reader in cyclone spy; do
  read -r one _ <<<"$(seconds $reader 1)"
  read -r many received <<<"$(seconds $reader "$count")"
  [ $reader = cyclone ] && received=$count
  rate[$reader]=$(awk -v n="$received" -v a="$one" -v b="$many" 'BEGIN { printf "%.0f", (n - 1) / ((b - a) / 1e6) }')
  label=$([ $reader = cyclone ] && echo "Cyclone C subscriber (cyclone_peer)" || echo "ptgraph spy echo --json")
  printf "  %-36s %8.2f %8.2f %10s %10s\n" "$label" "$(awk -v a="$one" 'BEGIN { print a / 1e6 }')" \
    "$(awk -v b="$many" 'BEGIN { print b / 1e6 }')" "$received" "${rate[$reader]}"
done
awk -v s="${rate[spy]}" -v c="${rate[cyclone]}" 'BEGIN { printf "  spy echo / Cyclone subscriber: %.2f\n", s / c }'
