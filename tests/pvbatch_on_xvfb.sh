#!/usr/bin/env bash
# @file tests/pvbatch_on_xvfb.sh
# @brief Runs a pvbatch script under a fresh X server (xvfb-run), searching for a free display
#        from DISPLAY_NUMBER. If the server goes before ParaView connects (pvbatch then aborts
#        with "bad X server connection", which says nothing of the picture), it tries once more
#        on another display; any other failure is the test's. The output goes through a file, not
#        a pipe: an X server that outlives xvfb-run (its clean-up failed) would hold a pipe open,
#        and the test would wait for it until its timeout.
# usage: bash tests/pvbatch_on_xvfb.sh XVFB_RUN PVBATCH DISPLAY_NUMBER SCRIPT [ARGS...]
set -u
xvfb_run=$1 pvbatch=$2 display=$3
shift 3
log=$(mktemp)
trap 'rm -f "$log"' EXIT
for attempt in 1 2; do
  "$xvfb_run" -a -n "$display" -e "$log" "$pvbatch" "$@" >> "$log" 2>&1
  status=$?
  cat "$log"
  if [ "$status" -eq 0 ] || ! grep -q "bad X server connection" "$log"; then exit "$status"; fi
  echo "pvbatch_on_xvfb: the X server on display $display went away (attempt $attempt)"
  : > "$log"
  display=$((display + 50))
done
exit "$status"
