#!/usr/bin/env bash
# step.sh NAME COMMAND...: runs one step of `make demo` / `make test` between a line saying it starts
# and one saying how long it took, so a newcomer sees where the minutes go.
name=$1
shift
start=$(date +%s)
echo "== $name"
"$@"
rc=$?
took=$(($(date +%s) - start))
if [ "$rc" -eq 0 ]; then
  echo "== $name: done in ${took} s"
else
  echo "== $name: FAILED after ${took} s (exit $rc)"
fi
exit "$rc"
