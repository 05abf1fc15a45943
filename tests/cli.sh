#!/usr/bin/env bash
# Command-line tests: run the burrow binary, check exit codes, messages and files.
# usage: tests/cli.sh BURROW SOURCE_DIR
set -u
burrow=$1
src=$2
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
cd "$work"
. "$src/tests/cli_lib.sh"

expect 0 "^commands:" -- --help
expect 0 "^burrow [0-9]+\.[0-9]+\.[0-9]+" -- --version
expect 0 "robot" -- help keys
expect 2 "unknown command" -- frobnicate
expect 2 "usage:" --
expect 2 "unknown topic" -- help nothing

# the generated key reference is current
"$burrow" help keys --markdown > keys.md
if cmp -s keys.md "$src/docs/scenario.md"; then ok; else bad "docs/scenario.md is stale: run make docs"; fi

# every command listed in --help answers --help
for c in $("$burrow" --help | awk '/^commands:/{f=1;next} /^$/{f=0} f{print $1}'); do
  if "$burrow" "$c" --help > /dev/null 2>&1; then ok; else bad "burrow $c --help failed"; fi
  if "$burrow" "$c" --help 2>&1 | grep -qiE "not implemented|todo"; then bad "burrow $c --help says not implemented"; else ok; fi
done

. "$src/tests/cli_commands.sh"
. "$src/tests/cli_readings.sh"

echo "$pass passed, $fail failed"
[ $fail -eq 0 ]
