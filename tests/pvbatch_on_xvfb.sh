#!/usr/bin/env bash
# @file tests/pvbatch_on_xvfb.sh
# @brief Runs a pvbatch script under a fresh X server (xvfb-run), searching for a free display
#        from DISPLAY_NUMBER. If the server goes before ParaView connects (pvbatch then aborts
#        with "bad X server connection", which says nothing of the picture), it tries once more
#        on another display; any other failure is the test's.
# usage: bash tests/pvbatch_on_xvfb.sh XVFB_RUN PVBATCH DISPLAY_NUMBER SCRIPT [ARGS...]
set -u
xvfb_run=$1 pvbatch=$2 display=$3
shift 3
log=$(mktemp)
trap 'rm -f "$log"' EXIT
for attempt in 1 2; do
  "$xvfb_run" -a -n "$display" -e /dev/stdout "$pvbatch" "$@" 2>&1 | tee "$log"
  status=${PIPESTATUS[0]}
  if [ "$status" -eq 0 ] || ! grep -q "bad X server connection" "$log"; then exit "$status"; fi
  echo "pvbatch_on_xvfb: the X server on display $display went away (attempt $attempt)"
  display=$((display + 50))
done
exit "$status"
