# The checks the command-line tests share (sourced by contract_test.sh and campaign_test.sh):
# counters `passed` and `failed`, and
#   expect CODE DESCRIPTION -- COMMAND...: the exit code, and for non-zero codes exactly one stderr
#     line starting "error: " and nothing on stdout;
#   check DESCRIPTION COMMAND...: the command succeeds.
passed=0
failed=0

expect() {
  local code=$1 what=$2
  shift 3
  "$@" >out.txt 2>err.txt
  local got=$?
  local ok=1
  [[ $got -eq $code ]] || ok=0
  if [[ $code -ne 0 ]]; then
    [[ $(grep -c '^error: ' err.txt) -eq 1 ]] || ok=0
    [[ ! -s out.txt ]] || ok=0
  fi
  if [[ $ok -eq 1 ]]; then
    passed=$((passed + 1))
  else
    failed=$((failed + 1))
    echo "FAIL: $what: expected exit $code, got $got"
    sed 's/^/  stderr: /' err.txt | head -5
  fi
}

check() {
  local what=$1
  shift
  if "$@"; then passed=$((passed + 1)); else failed=$((failed + 1)); echo "FAIL: $what"; fi
}
