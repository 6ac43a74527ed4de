#!/usr/bin/env bash
# Line and branch coverage of truav's own sources (not the tests, not generated code), per source
# folder, from the gcov counters of a build made with -DTRUAV_COVERAGE=ON after its tests ran.
# Usage: deploy/coverage_report.sh <build dir>     (deploy/test.sh --coverage calls it)
# Writes <build dir>/coverage.info and the HTML report <build dir>/coverage/index.html.
set -euo pipefail
ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
BUILD="${1:?usage: deploy/coverage_report.sh <build dir>}"
BUILD="$(cd "$BUILD" && pwd)"
if ! find "$BUILD" -name '*.gcda' -print -quit | grep -q .; then
  echo "coverage_report.sh: no coverage counters (*.gcda) under $BUILD: build with" \
       "-DTRUAV_COVERAGE=ON and run the tests first" >&2
  exit 2
fi
INFO="$BUILD/coverage.info"
RC=(--rc lcov_branch_coverage=1)
lcov --quiet "${RC[@]}" --capture --directory "$BUILD" --base-directory "$ROOT" \
  --output-file "$INFO.all" 2> "$BUILD/lcov.log"
lcov --quiet "${RC[@]}" --extract "$INFO.all" "$ROOT/*" --output-file "$INFO.ours" \
  2>> "$BUILD/lcov.log"
lcov --quiet "${RC[@]}" --remove "$INFO.ours" "$ROOT/tests/*" "$BUILD/*" "$ROOT/build*" \
  --output-file "$INFO" 2>> "$BUILD/lcov.log"
rm -f "$INFO.all" "$INFO.ours"

# Per folder: the sums of the LF/LH (lines found/hit) and BRF/BRH (branches) records of its files.
echo
echo "coverage of truav's sources (tests and generated code excluded):"
printf "  %-22s %16s %18s\n" folder lines branches
awk -v root="$ROOT/" '
  /^SF:/ { f = substr($0, 4); sub(root, "", f); n = split(f, p, "/"); d = p[1];
           for (i = 2; i < n; ++i) d = d "/" p[i]; dirs[d] = 1 }
  /^LF:/ { lf[d] += substr($0, 4); LF += substr($0, 4) }
  /^LH:/ { lh[d] += substr($0, 4); LH += substr($0, 4) }
  /^BRF:/ { bf[d] += substr($0, 5); BF += substr($0, 5) }
  /^BRH:/ { bh[d] += substr($0, 5); BH += substr($0, 5) }
  function pct(a, b) { return b > 0 ? sprintf("%5.1f %%", 100 * a / b) : "    -  " }
  function row(name, a, b, c, e) {
    return sprintf("  %-22s %7s %8s %8s %9s", name, pct(a, b), a "/" b, pct(c, e), c "/" e)
  }
  END {
    for (d in dirs) print row(d, lh[d], lf[d], bh[d], bf[d]) | "sort";
    close("sort");
    print row("all", LH, LF, BH, BF);
  }' "$INFO"
genhtml --quiet "${RC[@]}" --output-directory "$BUILD/coverage" "$INFO" >> "$BUILD/lcov.log" 2>&1 \
  && echo "HTML report: $BUILD/coverage/index.html"
