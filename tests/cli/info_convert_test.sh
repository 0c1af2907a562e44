#!/usr/bin/env bash
# cinesplat-cli info / convert end to end: usage CLI SHARED_DATA_DIR SCRATCH_DIR SOURCE_DIR.
# Exits 77 (ctest SKIP) when the shared real data is absent.
set -uo pipefail
cli="$1"; data="$2"; tmp="$3"; src="$4"
ply="$data/ply/train-1000.ply"
[[ -f "$ply" ]] || { echo "SKIP: $ply is absent; this test needs the shared real data"; exit 77; }
rm -rf "$tmp"; mkdir -p "$tmp"
failures=0
check() { if ! eval "$2"; then echo "FAIL: $1"; failures=$((failures + 1)); else echo "ok: $1"; fi; }

json="$("$cli" info "$ply" --json)"
check "info --json exits 0" "[[ $? -eq 0 ]]"
check "info --json count" 'grep -q "\"count\": 1000" <<<"$json"'
check "info --json sh degree" 'grep -q "\"sh_degree\": 3" <<<"$json"'
check "info --json format" 'grep -q "\"format\": \"ply\"" <<<"$json"'
check "info --json opacity range" 'grep -q "\"opacity\"" <<<"$json"'
text="$("$cli" info "$data/ply/guitar.compressed.ply")"
check "info reports compressed PLY" 'grep -q "format: *compressed-ply" <<<"$text" && grep -q "gaussians: *90854" <<<"$text"'

"$cli" -q convert "$ply" "$tmp/a.ply" && "$cli" -q convert "$tmp/a.ply" "$tmp/b.ply"
check "convert ply -> ply twice gives identical bytes" 'cmp -s "$tmp/a.ply" "$tmp/b.ply"'
"$cli" -q convert "$ply" "$tmp/a.splat"
check "convert ply -> splat writes 32-byte records" '[[ $(stat -c %s "$tmp/a.splat") -eq 32000 ]]'
"$cli" -q convert "$tmp/a.splat" "$tmp/c.ply"
check "convert splat -> ply keeps the count" '"$cli" info "$tmp/c.ply" | grep -q "gaussians: *1000"'

"$cli" -q convert "$ply" "$tmp/a.spz"
check "convert ply -> spz writes a gzip stream" '[[ "$(head -c 2 "$tmp/a.spz" | od -An -tx1 | tr -d " ")" == 1f8b ]]'
json="$("$cli" info --json "$tmp/a.spz")"
check "info reads .spz" 'grep -q "\"format\": \"spz\"" <<<"$json" && grep -q "\"count\": 1000," <<<"$json" && grep -q "\"sh_degree\": 3," <<<"$json"'
"$cli" -q convert "$tmp/a.spz" "$tmp/d.spz"
# Positions sit on the format's grid: a second trip keeps them (and so the bounds) exactly.
check "convert spz -> spz keeps the bounds exactly" \
  '[[ "$("$cli" info "$tmp/a.spz" | grep bounds)" == "$("$cli" info "$tmp/d.spz" | grep bounds)" ]]'
ksplat="$src/tests/data/ksplat/train-1000.l1.sh2.ksplat"  # made by the viewer's converter
text="$("$cli" info "$ksplat")"
check "info reads .ksplat" 'grep -q "format: *ksplat (compression level 1, version 0.1)" <<<"$text" && grep -q "gaussians: *1000" <<<"$text" && grep -q "sh degree: *2" <<<"$text"'
"$cli" -q convert "$ksplat" "$tmp/k.ply"
check "convert ksplat -> ply keeps the count" '"$cli" info "$tmp/k.ply" | grep -q "gaussians: *1000"'
check "convert to .ksplat is refused" '! "$cli" -q convert "$ply" "$tmp/k.ksplat" 2>/dev/null'
"$cli" -q render "$tmp/a.spz" --cpu --size 64x48 --out "$tmp/a.png"
check "render takes .spz" '[[ -s "$tmp/a.png" ]]'
# The loop as one file per frame, in each format, from a project whose scene is the .spz.
printf '{"format": "cinesplat-project", "version": 1, "scene": "a.spz"}\n' >"$tmp/p.cine.json"
for fmt in spz splat ply; do
  "$cli" -q simulate "$tmp/p.cine.json" --frames 3 --frames-dir "$tmp/frames-$fmt" --frame-format "$fmt" >/dev/null 2>&1
  check "simulate --frames-dir --frame-format $fmt writes 3 readable frames" \
    '[[ $(ls "$tmp/frames-$fmt" | wc -l) -eq 3 ]] && "$cli" info "$tmp/frames-$fmt/frame_0002.$fmt" | grep -q "gaussians: *1000"'
done
err="$("$cli" simulate "$tmp/p.cine.json" --frames-dir "$tmp/f" --frame-format jpg 2>&1)"; rc=$?
check "an unknown --frame-format is refused" '[[ $rc -ne 0 ]] && grep -q "jpg" <<<"$err"'

err="$("$cli" convert "$ply" "$tmp/x.compressed.ply" 2>&1)"; rc=$?
check "compressed PLY output refused" '[[ $rc -eq 1 ]] && grep -q "read-only" <<<"$err"'
err="$("$cli" info "$src/tests/data/bad/truncated.ply" 2>&1)"; rc=$?
check "bad input exits 1 naming the file" '[[ $rc -eq 1 ]] && grep -q "truncated.ply: byte" <<<"$err"'
err="$("$cli" convert "$src/tests/data/bad/bad_size.splat" "$tmp/y.ply" 2>&1)"; rc=$?
check "convert of a bad .splat exits 1" '[[ $rc -eq 1 ]] && grep -q "not a multiple of the 32-byte record" <<<"$err" && [[ ! -e "$tmp/y.ply" ]]'
exit $((failures > 0))
