#!/usr/bin/env bash
# Builds everything (host, host with ASan+UBSan, the STM32F405 board image, its QEMU variant) and
# runs every test. Installs what it needs first. FTSKILL_PRESETS="host qemu" picks the presets.
# The counts come from the JUnit file ctest writes for each preset (build/PRESET/ctest-junit.xml),
# not from its printed summary. Exit status 0 only when every build and every test passed and
# every preset left its results. The last line is the total: "total: N passed, M failed".
set -uo pipefail
cd "$(dirname "$0")"
bash cmake/install-deps.sh || { echo "test-all: installing the dependencies failed"; exit 1; }

# Prints "PASSED FAILED SKIPPED" for one ctest JUnit file; exits 1 when it has no test case.
# Writes each failed test's preset ($3), name and the last lines of its output to the file $2, so that the
# end of the log (all a CI page may show) says what failed.
# A test that did not run counts as failed (missing executable, failed fixture), as ctest counts
# it, unless it skipped itself (SKIP_RETURN_CODE, SKIP_REGULAR_EXPRESSION); disabled tests are
# not counted.
junit_counts() {
  python3 - "$1" "$2" "$3" <<'PY'
import sys
import xml.etree.ElementTree as ET
try:
    root = ET.parse(sys.argv[1]).getroot()
except (OSError, ET.ParseError) as e:
    print(f"test-all: cannot read {sys.argv[1]}: {e}", file=sys.stderr)
    sys.exit(1)
passed = failed = skipped = 0
report = []
def failed_case(case):
    out = case.findtext("system-out") or ""
    tail = out.rstrip().splitlines()[-25:]
    report.append("--- failed (" + sys.argv[3] + "): " + case.get("name", "?") + "\n" + "\n".join("    " + l for l in tail))
cases = root.iter("testcase")
for case in cases:
    status = case.get("status", "")
    skip = case.find("skipped")
    if status == "disabled":
        continue
    if case.find("failure") is not None or case.find("error") is not None or status == "fail":
        failed += 1
        failed_case(case)
    elif skip is not None or status == "notrun":
        if skip is not None and skip.get("message", "").startswith("SKIP_"):
            skipped += 1
        else:
            failed += 1
            failed_case(case)
    else:
        passed += 1
if passed + failed + skipped == 0:
    print(f"test-all: {sys.argv[1]} lists no test", file=sys.stderr)
    sys.exit(1)
with open(sys.argv[2], "a") as f:
    for r in report:
        f.write(r + "\n")
print(passed, failed, skipped)
PY
}

presets=(${FTSKILL_PRESETS:-host host-asan stm32f405 qemu})
passed=0
failed=0
skipped=0
broken=()
failures=$(mktemp)
trap 'rm -f "$failures"' EXIT
for preset in "${presets[@]}"; do
  echo "=== ${preset}: configure and build"
  if ! cmake --preset "$preset" >"build-${preset}.configure.log" 2>&1; then
    cat "build-${preset}.configure.log"; broken+=("$preset (configure)"); continue
  fi
  if ! cmake --build --preset "$preset" -j "$(nproc)"; then
    broken+=("$preset (build)"); continue
  fi
  echo "=== ${preset}: test"
  junit="$PWD/build/${preset}/ctest-junit.xml"
  rm -f "$junit"
  ctest --preset "$preset" --output-junit "$junit" 2>&1 | tee "build/${preset}/ctest.log"
  ctest_rc=${PIPESTATUS[0]}
  if [ ! -s "$junit" ] || ! counts=$(junit_counts "$junit" "$failures" "$preset"); then
    broken+=("$preset (no test results in $junit)"); continue
  fi
  read -r n_passed n_failed n_skipped <<<"$counts"
  echo "=== ${preset}: ${n_passed} passed, ${n_failed} failed, ${n_skipped} skipped"
  passed=$((passed + n_passed))
  failed=$((failed + n_failed))
  skipped=$((skipped + n_skipped))
  if [ "$ctest_rc" -ne 0 ] && [ "$n_failed" -eq 0 ]; then
    broken+=("$preset (ctest exited ${ctest_rc} with no failed test)")
  fi
done
rm -f build-*.configure.log

echo
if [ -s "$failures" ]; then
  echo "test-all: what failed, with the end of its output:"
  cat "$failures"
fi
if [ ${#broken[@]} -gt 0 ]; then
  echo "test-all: broken: ${broken[*]}"
fi
if [ "$skipped" -gt 0 ]; then
  echo "test-all: ${skipped} tests skipped themselves"
fi
echo "total: ${passed} passed, ${failed} failed"
[ ${#broken[@]} -eq 0 ] && [ "$failed" -eq 0 ]
