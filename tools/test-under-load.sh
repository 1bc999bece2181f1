#!/usr/bin/env bash
# The test command (tools/test.sh) on a busy machine: two CPU-bound
# processes (stress-ng --cpu 2) run beside it from start to end, so that a
# test which depends on the clock rather than on what it checks shows
# itself. Not part of .ci/run; run it before trusting a test that waits.
set -euo pipefail
here="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
if ! command -v stress-ng >/dev/null; then
  echo "test-under-load: installing stress-ng from Debian"
  apt-get update -qq && DEBIAN_FRONTEND=noninteractive apt-get install -y -qq stress-ng >/dev/null
fi
stress-ng --cpu "${LOAD_CPUS:-2}" --quiet &
load=$!
trap 'kill "$load" 2>/dev/null; wait "$load" 2>/dev/null || true' EXIT
echo "test-under-load: stress-ng --cpu ${LOAD_CPUS:-2} (pid $load) beside tools/test.sh"
"$here/test.sh" "$@"
