#!/usr/bin/env bash
# Builds everything (host, host with ASan+UBSan, the STM32F405 board image, its QEMU variant) and
# runs every test. Installs what it needs first. Exit status 0 only when every build and every
# test passed. The last line is the total: "total: N passed, M failed".
set -uo pipefail
cd "$(dirname "$0")"
bash cmake/install-deps.sh || { echo "test-all: installing the dependencies failed"; exit 1; }

presets=(${FTSKILL_PRESETS:-host host-asan stm32f405 qemu})
passed=0
failed=0
broken=()
for preset in "${presets[@]}"; do
  echo "=== ${preset}: configure and build"
  if ! cmake --preset "$preset" >"build-${preset}.configure.log" 2>&1; then
    cat "build-${preset}.configure.log"; broken+=("$preset (configure)"); continue
  fi
  if ! cmake --build --preset "$preset" -j "$(nproc)"; then
    broken+=("$preset (build)"); continue
  fi
  echo "=== ${preset}: test"
  log="build/${preset}/ctest.log"
  ctest --preset "$preset" 2>&1 | tee "$log"
  summary=$(grep -E '[0-9]+% tests passed, [0-9]+ tests? failed out of [0-9]+' "$log" | tail -n 1)
  if [ -z "$summary" ]; then
    broken+=("$preset (ctest gave no summary)"); continue
  fi
  n_failed=$(sed -E 's/.* ([0-9]+) tests? failed out of ([0-9]+).*/\1/' <<<"$summary")
  n_total=$(sed -E 's/.* ([0-9]+) tests? failed out of ([0-9]+).*/\2/' <<<"$summary")
  passed=$((passed + n_total - n_failed))
  failed=$((failed + n_failed))
done
rm -f build-*.configure.log

echo
if [ ${#broken[@]} -gt 0 ]; then
  echo "test-all: broken: ${broken[*]}"
fi
echo "total: ${passed} passed, ${failed} failed"
[ ${#broken[@]} -eq 0 ] && [ "$failed" -eq 0 ]
