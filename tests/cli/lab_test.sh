#!/usr/bin/env bash
# scripts/lab.sh --quick end to end: usage CLI SOURCE_DIR SCRATCH_DIR. Runs the quick lab into the
# scratch folder, writes the tables into a copy of docs/lab.md, then checks the JSON schema and
# every chart (tests/cli/lab_check.py). The shared-data scenes are left out (and named in the
# JSON's "skipped") when ../shared/data is absent. Exits 77 (ctest SKIP) only without matplotlib,
# which scripts/setup.sh installs (python3-matplotlib in scripts/packages.txt).
set -euo pipefail
cli="$1"; src="$2"; tmp="$3"
if ! /usr/bin/python3 -c "import matplotlib" 2>/dev/null; then
  echo "SKIP: /usr/bin/python3 has no matplotlib (install python3-matplotlib: scripts/setup.sh does)"; exit 77
fi
rm -rf "$tmp"; mkdir -p "$tmp"
cp "$src/docs/lab.md" "$tmp/lab.md"
"$src/scripts/lab.sh" --quick --out "$tmp/out" --doc "$tmp/lab.md" --cli "$cli"
/usr/bin/python3 "$src/tests/cli/lab_check.py" "$tmp/out" "$tmp/lab.md"
