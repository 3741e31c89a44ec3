# Shared by the hostile-input probes (tests/cli/*.sh that `source` it): failures counted, KEEP_GOING=1 reports
# every failing probe instead of stopping at the first (to list what old code gets wrong), and the one shape of
# a refusal: exit 2 and one error line naming what was wrong. Expects $bin; sets $out and $rc.
failures=0
fail() { echo "FAIL: $*" | head -c "${FAIL_CHARS:-800}"; echo; failures=$((failures + 1)); [ "${KEEP_GOING:-0}" = 1 ] || exit 1; }
# expect_error PATTERN ARGS...: `$bin ARGS` exits 2 within EXPECT_SECONDS (default 60) with one error line
# containing PATTERN.
expect_error() {
  local pat=$1; shift
  out=$(timeout -k 5 "${EXPECT_SECONDS:-60}" "$bin" "$@" 2>&1 </dev/null); rc=$?
  [ $rc -eq 2 ] || { fail "'$*' exited $rc, expected 2: $out"; return 1; }
  echo "$out" | grep -qF -- "$pat" || { fail "'$*' error lacks '$pat': $out"; return 1; }
  [ "$(echo "$out" | grep -c 'error')" -eq 1 ] || { fail "'$*' printed more than one error: $out"; return 1; }
}
# The last line: every probe passed, or how many failed.
probes_done() {
  [ "$failures" -eq 0 ] || { echo "$failures probes failed"; exit 1; }
  echo "ok"
}
