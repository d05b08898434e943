#!/bin/sh
# Runs one zmpc command and checks how it ends (tests/cli/CMakeLists.txt):
#   check_cli.sh --exit N [--stderr REGEX] [--stdout REGEX] [--stdin FILE] [--output FILE]
#                [--output-regex REGEX] -- COMMAND ARGS...
# --exit: the expected exit code. --stderr: stderr must be exactly one line matching the
# extended regex (without --stderr it must be empty). --stdout: stdout must match.
# --output: the file that COMMAND writes with -o; it is removed first, then it must exist
# after exit code 0 or 1 and must not exist otherwise; FILE.tmp must never be left behind.
# --output-regex: the output file must match.
set -u
exit_code= stderr_re= stdout_re= stdin=/dev/null output= output_re=
while [ $# -gt 0 ]; do
  case $1 in
    --exit) exit_code=$2; shift 2 ;;
    --stderr) stderr_re=$2; shift 2 ;;
    --stdout) stdout_re=$2; shift 2 ;;
    --stdin) stdin=$2; shift 2 ;;
    --output) output=$2; shift 2 ;;
    --output-regex) output_re=$2; shift 2 ;;
    --) shift; break ;;
    *) echo "check_cli.sh: unknown option $1"; exit 2 ;;
  esac
done
tmp=$(mktemp -d) || exit 2
trap 'rm -rf "$tmp"' EXIT
[ -n "$output" ] && rm -f "$output" "$output.tmp"

"$@" <"$stdin" >"$tmp/out" 2>"$tmp/err"
got=$?
fail=0
if [ "$got" != "$exit_code" ]; then
  echo "FAIL: exit code $got, expected $exit_code"; fail=1
fi
lines=$(wc -l <"$tmp/err")
if [ -n "$stderr_re" ]; then
  if [ "$lines" != 1 ]; then echo "FAIL: stderr has $lines lines, expected 1"; fail=1; fi
  if ! grep -Eq -- "$stderr_re" "$tmp/err"; then
    echo "FAIL: stderr does not match: $stderr_re"; fail=1
  fi
elif [ -s "$tmp/err" ]; then
  echo "FAIL: stderr is not empty"; fail=1
fi
if [ -n "$stdout_re" ] && ! grep -Eq -- "$stdout_re" "$tmp/out"; then
  echo "FAIL: stdout does not match: $stdout_re"; fail=1
fi
if [ -n "$output" ]; then
  if [ "$got" = 0 ] || [ "$got" = 1 ]; then
    [ -s "$output" ] || { echo "FAIL: $output was not written"; fail=1; }
  elif [ -e "$output" ]; then
    echo "FAIL: $output exists after a failure"; fail=1
  fi
  [ -e "$output.tmp" ] && { echo "FAIL: $output.tmp was left behind"; fail=1; }
  if [ -n "$output_re" ] && ! grep -Eq -- "$output_re" "$output" 2>/dev/null; then
    echo "FAIL: $output does not match: $output_re"; fail=1
  fi
fi
echo "--- stderr:"; cat "$tmp/err"
echo "--- stdout (first lines):"; head -c 600 "$tmp/out"; echo
exit $fail
