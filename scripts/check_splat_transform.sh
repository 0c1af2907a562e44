#!/usr/bin/env bash
# Interop check: the third-party converter @playcanvas/splat-transform (npm) must read our PLY
# without complaint. Installs it (once) into a cache folder outside the repository, converts our
# PLY of ../shared/data/ply/train-1000.ply to .ply, .compressed.ply and .spz (versions 3 and 4) with it, reads them back
# with cinesplat-cli, and has it convert our .spz back to PLY.
#
# usage: scripts/check_splat_transform.sh [CLI] [SHARED_DATA_DIR] [SCRATCH_DIR]
# env:   CINE_NPM_CACHE (default ~/.cache/cinesplat/npm)
# exit:  0 pass, 1 fail, 77 skipped (no npm / no network / no shared data; ctest SKIP_RETURN_CODE)
set -uo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
cli="${1:-$root/build/app/cinesplat-cli}"
data="${2:-$root/../shared/data}"
tmp="${3:-$root/build/test-tmp/splat_transform}"
cache="${CINE_NPM_CACHE:-$HOME/.cache/cinesplat/npm}"
src="$data/ply/train-1000.ply"

skip() { echo "SKIP: $*"; exit 77; }
die() { echo "FAIL: $*"; exit 1; }

[[ -f "$src" ]] || skip "$src is absent (this check needs the shared real data)"
[[ -x "$cli" ]] || die "cinesplat-cli not found at $cli (build it first)"
command -v npm >/dev/null || skip "npm is not installed"

tool="$cache/node_modules/.bin/splat-transform"
if [[ ! -x "$tool" ]]; then
  echo "installing @playcanvas/splat-transform into $cache"
  mkdir -p "$cache"
  timeout 300 npm install --prefix "$cache" --no-audit --no-fund --loglevel=error @playcanvas/splat-transform \
    >"$cache/install.log" 2>&1 || skip "npm install of @playcanvas/splat-transform failed (offline?): $(tail -3 "$cache/install.log")"
fi
[[ -x "$tool" ]] || skip "npm installed no splat-transform executable in $cache"
echo "splat-transform: $("$tool" --version 2>&1 | head -1)"

rm -rf "$tmp" && mkdir -p "$tmp"
"$cli" -q convert "$src" "$tmp/ours.ply" || die "cinesplat-cli convert failed"

for out in theirs.ply theirs.compressed.ply; do
  log="$tmp/$out.log"
  # --no-tty: plain progress lines. The tool must exit 0, write the file and print no warning or error.
  timeout 120 "$tool" --no-tty -w "$tmp/ours.ply" "$tmp/$out" >"$log" 2>&1
  rc=$?
  [[ $rc -eq 0 ]] || die "splat-transform exited $rc converting our PLY to $out: $(tail -5 "$log")"
  [[ -s "$tmp/$out" ]] || die "splat-transform wrote no $out"
  # Its progress lines ("▸ [1/2] Input PATH") echo our paths, which may contain any word: skip them.
  complaints="$(grep -v '^▸ \[' "$log" | grep -iwE 'warn(ing)?|error|invalid|unsupported' | head -3)"
  [[ -z "$complaints" ]] || die "splat-transform complained: $complaints"
  json="$("$cli" -q info --json "$tmp/$out")" || die "cinesplat-cli cannot read splat-transform's $out"
  grep -q '"count": 1000,' <<<"$json" || die "$out does not hold 1000 Gaussians: $json"
  grep -q '"sh_degree": 3,' <<<"$json" || die "$out lost SH degree 3"
  echo "ok: splat-transform read our PLY and wrote $out ($(stat -c %s "$tmp/$out") bytes); we read it back: 1000 Gaussians, SH degree 3"
done
# .spz both ways: their version 3 file of our PLY read by us, and our .spz read by them (back to PLY).
timeout 120 "$tool" --no-tty -w --spz-version 3 "$tmp/ours.ply" "$tmp/theirs.spz" >"$tmp/theirs.spz.log" 2>&1 ||
  die "splat-transform could not write .spz: $(tail -5 "$tmp/theirs.spz.log")"
"$cli" -q convert "$tmp/ours.ply" "$tmp/ours.spz" || die "cinesplat-cli convert to .spz failed"
timeout 120 "$tool" --no-tty -w "$tmp/ours.spz" "$tmp/ours-via-theirs.ply" >"$tmp/ours.spz.log" 2>&1 ||
  die "splat-transform could not read our .spz: $(tail -5 "$tmp/ours.spz.log")"
complaints="$(grep -v '^▸ \[' "$tmp/ours.spz.log" | grep -iwE 'warn(ing)?|error|invalid|unsupported' | head -3)"
[[ -z "$complaints" ]] || die "splat-transform complained reading our .spz: $complaints"
cmp -s <(gzip -dc "$tmp/ours.spz") <(gzip -dc "$tmp/theirs.spz") ||
  die "our .spz and splat-transform's .spz of the same PLY differ once inflated (same layout and quantisation expected)"
echo "ok: splat-transform wrote theirs.spz ($(stat -c %s "$tmp/theirs.spz") bytes) and read ours.spz ($(stat -c %s "$tmp/ours.spz") bytes); inflated, the two are byte-identical"
# Their default .spz is version 4 (zstd streams): we decode it to the very scene of their version 3.
timeout 120 "$tool" --no-tty -w "$tmp/ours.ply" "$tmp/theirs-v4.spz" >"$tmp/theirs-v4.spz.log" 2>&1 ||
  die "splat-transform could not write a version 4 .spz: $(tail -5 "$tmp/theirs-v4.spz.log")"
"$cli" -q convert "$tmp/theirs-v4.spz" "$tmp/theirs-v4.ply" && "$cli" -q convert "$tmp/theirs.spz" "$tmp/theirs-v3.ply" ||
  die "cinesplat-cli cannot read splat-transform's version 4 .spz"
cmp -s "$tmp/theirs-v4.ply" "$tmp/theirs-v3.ply" || die "splat-transform's version 4 and version 3 .spz decode to different scenes"
echo "ok: splat-transform's version 4 .spz ($(stat -c %s "$tmp/theirs-v4.spz") bytes) decodes to the same PLY bytes as its version 3"
# Their quantised files, decoded by our reader, and ours decoded by theirs must describe the same
# scene as the PLY: bounds and mean activated attributes agree to within the formats' quantisation.
"$cli" -q info --json "$tmp/ours.ply" >"$tmp/ours.json" && "$cli" -q info --json "$tmp/theirs.compressed.ply" >"$tmp/theirs.json" &&
  "$cli" -q info --json "$tmp/theirs.spz" >"$tmp/theirs.spz.json" &&
  "$cli" -q info --json "$tmp/ours-via-theirs.ply" >"$tmp/ours-via-theirs.json" || die "cinesplat-cli info failed"
for other in theirs.json theirs.spz.json ours-via-theirs.json; do
node -e '
  const fs = require("fs");
  const a = JSON.parse(fs.readFileSync(process.argv[1])), b = JSON.parse(fs.readFileSync(process.argv[2]));
  const checks = [["bounds.min", a.bounds.min, b.bounds.min, 1e-3], ["bounds.max", a.bounds.max, b.bounds.max, 1e-3],
    ["opacity.mean", [a.opacity.mean], [b.opacity.mean], 2e-3], ["scale.mean", [a.scale.mean], [b.scale.mean], 1e-3],
    ["color_dc.mean", ["r","g","b"].map(c => a.color_dc[c].mean), ["r","g","b"].map(c => b.color_dc[c].mean), 2e-3]];
  for (const [name, x, y, tol] of checks)
    for (let i = 0; i < x.length; ++i)
      if (Math.abs(x[i] - y[i]) > tol) { console.log(`FAIL: ${name}[${i}]: ours ${x[i]}, via ${process.argv[2]} ${y[i]}`); process.exit(1); }
  console.log(`ok: ${process.argv[2]} describes the same bounds and mean attributes as our PLY`);
' "$tmp/ours.json" "$tmp/$other" || exit 1
done
if cmp -s "$tmp/ours.ply" "$tmp/theirs.ply"; then
  echo "ok: splat-transform's .ply output is byte-identical to ours"
else
  echo "note: splat-transform's .ply output differs in bytes from ours (counts match)"
fi
