# tests/cli_lib.sh — helpers of the command-line tests (sourced; needs $burrow)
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

