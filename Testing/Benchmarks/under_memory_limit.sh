#!/usr/bin/env bash
# Runs a command under a virtual-memory limit (ulimit -v) and passes when it fails
# cleanly: exit status 1, an error and not a signal (134 is an abort), with a message
# matching PATTERN.
#   usage: under_memory_limit.sh LIMIT_KB PATTERN COMMAND...
set -u
limit=$1 pattern=$2
shift 2
out=$( (ulimit -v "$limit" && exec "$@") 2>&1)
rc=$?
printf '%s\n' "$out" | tail -3
if [ "$rc" -ne 1 ]; then
  echo "exit status $rc under a $limit KB limit, expected 1 (an error)"
  exit 1
fi
if ! printf '%s\n' "$out" | grep -q -- "$pattern"; then
  echo "no message matching '$pattern'"
  exit 1
fi
echo "failed cleanly under a $limit KB limit"
