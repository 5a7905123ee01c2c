# Shared by CLI tests (test/cli/*.sh): a temporary folder, failure counting and
# expect_run. Source it after setting CLI_NAME; it sets TMP and failures.
TMP=$(mktemp -d "${TMPDIR:-/tmp}/${CLI_NAME}.XXXXXX")
trap 'rm -rf "$TMP"' EXIT
failures=0

fail() {
  echo "FAIL: $*" >&2
  failures=$((failures + 1))
}

# expect_run <timeout s> <program> <name> <exit code> <text> -- <args...>
# Runs the program, checks its exit status and that its stderr or stdout
# contains the text (fixed string). Returns 0 when both hold.
expect_run() {
  local limit=$1 prog=$2 name=$3 want=$4 text=$5
  shift 5
  [[ "$1" == "--" ]] && shift
  local err="$TMP/$name.stderr" out="$TMP/$name.stdout" code
  timeout "$limit" "$prog" "$@" >"$out" 2>"$err"
  code=$?
  if [[ $code -ne $want ]]; then
    fail "$name: exit status $code, expected $want (args: $*); stderr:"
    tail -n 5 "$err" | sed 's/^/    /' >&2
    return 1
  fi
  if ! grep -qF -- "$text" "$err" "$out"; then
    fail "$name: output does not contain '$text'; stderr:"
    tail -n 5 "$err" | sed 's/^/    /' >&2
    return 1
  fi
  echo "ok: $name (exit $code): $(grep -hF -- "$text" "$err" "$out" | head -n 1)"
}
