#!/usr/bin/env bash
# The application's layers (README, layout): the command line (app/cli/) is
# the top; no other app/ module includes one of its headers or names one of
# its symbols (bw_cli_*, bw_cmd_*: the stop flag, options, commands), so the
# stop flag and options reach the modules only as arguments.
# usage: tests/app_layers.sh SOURCE_DIR
set -u
src=$1
fail=0
cd "$src/app" || { echo "app_layers: no app/ folder in $src"; exit 1; }
headers=$(cd cli && ls *.h 2>/dev/null)
if [ -z "$headers" ]; then
  echo "app_layers: app/cli/ has no headers (the check would check nothing)"
  exit 1
fi
nfiles=0
for f in $(find . -path ./cli -prune -o \( -name '*.c' -o -name '*.h' -o -name '*.cpp' \) -print | sort); do
  nfiles=$((nfiles + 1))
  for h in $headers; do
    if grep -nE "^[[:space:]]*#[[:space:]]*include[[:space:]]*[\"<]([^\">]*/)?$h[\">]" "$f"; then
      echo "app_layers: app/${f#./} includes the command line's $h"
      fail=1
    fi
  done
  if grep -nE '\bbw_(cli|cmd)_[A-Za-z0-9_]+' "$f"; then
    echo "app_layers: app/${f#./} names a command-line symbol (bw_cli_*, bw_cmd_*): pass it as an argument"
    fail=1
  fi
done
if [ "$nfiles" -lt 10 ]; then
  echo "app_layers: only $nfiles files under app/ outside app/cli/ (expected the modules' sources)"
  exit 1
fi
[ $fail -eq 0 ] && echo "app_layers: $nfiles files outside app/cli/, none uses the command line's headers or symbols"
exit $fail
