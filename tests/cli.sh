#!/usr/bin/env bash
# Command-line tests: run the burrow binary, check exit codes, messages and files.
# usage: tests/cli.sh BURROW SOURCE_DIR
set -u
burrow=$1
src=$2
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
cd "$work"
pass=0
fail=0
ok() { pass=$((pass + 1)); }
bad() { fail=$((fail + 1)); echo "FAIL: $*"; }

# expect CODE PATTERN -- ARGS...: exit code and a line on stderr matching PATTERN
expect() {
  local code=$1 pat=$2
  shift 3
  "$burrow" "$@" > out.txt 2> err.txt
  local rc=$?
  if [ $rc -ne "$code" ]; then bad "burrow $* exited $rc, expected $code: $(head -c 300 err.txt)"; return; fi
  if [ -n "$pat" ] && ! grep -qE -- "$pat" err.txt out.txt; then
    bad "burrow $*: no line matching '$pat' in: $(head -c 300 err.txt)"; return
  fi
  if [ "$code" -eq 2 ] && [ "$pat" != "usage:" ] && [ "$(wc -l < err.txt)" -ne 1 ]; then
    bad "burrow $*: expected exactly one error line, got: $(cat err.txt)"; return
  fi
  ok
}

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
