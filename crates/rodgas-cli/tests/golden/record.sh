#!/usr/bin/env bash
# Re-record the golden outputs of tests/golden.rs with the current code.
# Only after an intended change of behaviour; say why in the commit.
set -euo pipefail
here="$(cd "$(dirname "$0")" && pwd)"
root="$here/../../../.."
cd "$root"
cargo build --release -p rodgas-cli
bin="$root/target/release/rodgas"
# Keep in step with RUNS in tests/golden.rs.
python3 - "$root/crates/rodgas-cli/tests/golden.rs" > "$here/cases.txt" <<'PY'
import re, sys
src = open(sys.argv[1]).read()
body = src.split("pub const RUNS")[1].split("];")[0]
for name, args in re.findall(r'\(\s*"([a-z0-9_]+)",\s*"([^"]*)",?\s*\)', body):
    print(name + "\t" + args)
PY
while IFS=$'\t' read -r name args; do
  rm -rf "$here/$name" "$here/$name.tmp"
  # shellcheck disable=SC2086
  "$bin" run $args --out "$here/$name.tmp" > /dev/null
  mkdir -p "$here/$name"
  cp "$here/$name.tmp/summary.json" "$here/$name.tmp"/*.csv "$here/$name/" 2>/dev/null || cp "$here/$name.tmp/summary.json" "$here/$name/"
  rm -rf "$here/$name.tmp"
  # The wall-clock time is the one field that is not a function of the inputs.
  python3 -c 'import json,sys; f=sys.argv[1]; s=json.load(open(f)); s["run"].pop("wall_time_s",None); json.dump(s,open(f,"w"),indent=1)' "$here/$name/summary.json"
done < "$here/cases.txt"
rm -f "$here/cases.txt"
tmp=$(mktemp -d)
"$bin" reproduce --preset quick --out "$tmp/rep" > /dev/null
cp "$tmp/rep/checks.json" "$here/quick_checks.json"
rm -rf "$tmp"
