# skip WHY...: the test cannot run here. Prints "SKIPPED: WHY" and exits 77 (ctest:
# SKIP_RETURN_CODE, reported skipped, never passed); with UAVRELAY_REQUIRE_ALL=1 (CI,
# where scripts/bootstrap installs every tool) it fails instead (exit 1), saying why.
# Source it (bash): . "$here/scripts/lib/skip.sh"
skip() {
  if [ "${UAVRELAY_REQUIRE_ALL:-}" = 1 ]; then
    echo "FAIL: cannot run, and UAVRELAY_REQUIRE_ALL=1: $*" >&2
    exit 1
  fi
  echo "SKIPPED: $*"
  exit 77
}
# npm_ci DIR: `npm ci` in DIR (log DIR/npm.log). A registry that does not answer `npm ping`
# is a skip; a registry that answers while `npm ci` fails is a failure (a broken lock
# file, a package gone), never a skip.
npm_ci() {
  if (cd "$1" && npm ci --no-audit --no-fund --loglevel=error > npm.log 2>&1); then return 0; fi
  cat "$1/npm.log"
  if ! npm ping > /dev/null 2>&1; then skip "the npm registry does not answer (npm ping)"; fi
  echo "FAIL: npm ci failed in $1 although the registry answers" >&2
  exit 1
}
