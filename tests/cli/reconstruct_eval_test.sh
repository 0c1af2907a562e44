#!/usr/bin/env bash
# cinesplat-cli reconstruct / eval end to end on the real lego capture at 50x50 (a few seconds):
# usage CLI SHARED_DATA_DIR SCRATCH_DIR. Exits 77 (ctest SKIP) when the shared real data is absent.
set -uo pipefail
cli="$1"; data="$2"; tmp="$3"
lego="$data/nerf_synthetic/lego"
[[ -f "$lego/transforms_train.json" ]] || { echo "SKIP: $lego is absent; this test needs the shared real data"; exit 77; }
rm -rf "$tmp"; mkdir -p "$tmp"
failures=0
check() { if ! eval "$2"; then echo "FAIL: $1"; failures=$((failures + 1)); else echo "ok: $1"; fi; }
png_size() { python3 -c "import struct, sys; d = open(sys.argv[1], 'rb').read(24); print('%dx%d' % struct.unpack('>II', d[16:24]))" "$1"; }
json_number() { python3 -c "import json,sys; print(json.load(open(sys.argv[1]))[sys.argv[2]])" "$1" "$2"; }
common=(--downscale 16 --holdout 8 --init-points 2000 --progress-every 100)

out="$("$cli" reconstruct "$lego" --out "$tmp/a.ply" --iterations 300 "${common[@]}" 2>"$tmp/a.log")"; rc=$?
check "reconstruct exits 0" "[[ $rc -eq 0 ]]"
check "reconstruct writes a PLY the CLI reads" '"$cli" info "$tmp/a.ply" | grep -q "gaussians:"'
check "progress lines carry iteration, loss, PSNR, count, speed and the time left" \
  'grep -qE "iteration 300/300 +loss [0-9.]+ +psnr [0-9.]+ dB +gaussians [0-9]+ +[0-9.]+ it/s +[0-9]+ s left" "$tmp/a.log"'
check "held-out scores printed" 'grep -qE "held-out views: [0-9]+ +PSNR [0-9.]+ dB" <<<"$out"'
check "evaluation JSON written" '[[ -f "$tmp/a.ply.eval.json" ]]'
psnr_train=$(json_number "$tmp/a.ply.eval.json" mean_psnr)
check "held-out PSNR above 16 dB after 300 iterations (random start ~10 dB; found $psnr_train)" "python3 -c 'import sys; sys.exit(0 if $psnr_train > 16 else 1)'"

"$cli" eval "$tmp/a.ply" "$lego" --split train --holdout 8 --downscale 16 --output "$tmp/eval.json" >/dev/null; rc=$?
check "eval exits 0" "[[ $rc -eq 0 ]]"
psnr_eval=$(json_number "$tmp/eval.json" mean_psnr)
"$cli" -q eval "$tmp/a.ply" "$lego" --split train --holdout 8 --downscale 16 --renders "$tmp/renders" >/dev/null
check "eval --renders writes render|truth pairs (100x50)" \
  '[[ $(ls "$tmp/renders"/*.png | wc -l) -eq 11 ]] && [[ $(png_size "$(ls "$tmp/renders"/*.png | head -1)") == 100x50 ]]'
check "eval scores the held-out views as reconstruct did ($psnr_eval vs $psnr_train)" \
  "python3 -c 'import sys; sys.exit(0 if abs($psnr_eval - $psnr_train) < 1e-3 else 1)'"

# A checkpoint at 200 of the same 300-iteration run, resumed: the same PLY bytes as one run.
"$cli" -q reconstruct "$lego" --out "$tmp/b.ply" --iterations 300 --checkpoint "$tmp/at200.ckpt" --checkpoint-every 200 \
  "${common[@]}" 2>/dev/null
"$cli" -q reconstruct "$lego" --out "$tmp/c.ply" --iterations 300 --resume "$tmp/at200.ckpt" "${common[@]}" 2>/dev/null
err="$("$cli" reconstruct "$lego" --out "$tmp/d.ply" --iterations 300 --resume "$tmp/at200.ckpt" --loss l1ssim \
  "${common[@]}" 2>&1)"; rc=$?
check "resume with another --loss exits 1 naming the option" '[[ $rc -eq 1 ]] && grep -q "loss: checkpoint l2, this run l1ssim" <<<"$err"' 
check "two runs give the same bytes" 'cmp -s "$tmp/a.ply" "$tmp/b.ply"'
check "checkpoint + resume gives the same bytes as one run" 'cmp -s "$tmp/a.ply" "$tmp/c.ply"'

# Ctrl-C: stops after the current iteration, saves a usable PLY and a checkpoint, exits 130.
"$cli" reconstruct "$lego" --out "$tmp/int.ply" --iterations 100000 "${common[@]}" >"$tmp/int.out" 2>"$tmp/int.log" &
pid=$!
for _ in $(seq 100); do grep -q "iteration 100/" "$tmp/int.log" 2>/dev/null && break; sleep 0.2; done
kill -INT "$pid"; wait "$pid"; rc=$?
check "SIGINT exits 130 (found $rc)" "[[ $rc -eq 130 ]]"
check "SIGINT saves a usable PLY" '"$cli" info "$tmp/int.ply" | grep -q "gaussians:"'
check "SIGINT saves a checkpoint" '[[ -s "$tmp/int.ply.ckpt" ]] && grep -q "interrupted at iteration" "$tmp/int.log"'

# A wall-clock budget: the run ends on time, its last progress line at 100% with nothing left.
# The budget is the whole command's: loading and a reserve for saving and scoring come off the loop's.
t0=$(date +%s.%N)
"$cli" reconstruct "$lego" --out "$tmp/t.ply" --time 3s "${common[@]}" >"$tmp/t.out" 2>"$tmp/t.log"; rc=$?
wall=$(python3 -c "print($(date +%s.%N) - $t0)")
check "reconstruct --time 3s exits 0, its last progress line at 100% with 0 s left" \
  '[[ $rc -eq 0 ]] && tail -n 5 "$tmp/t.log" | grep -qE "iteration [0-9]+ \(100%\) .* 0 s left" && grep -q "held-out views" "$tmp/t.out"'
loading=$(sed -nE 's/.*time budget 3 s: ([0-9.]+) s loading, 2.0 s kept for saving and evaluating, ([0-9.]+) s training.*/\1/p' "$tmp/t.log")
check "reconstruct --time logs its split and ends within the budget (or loading plus the 1 s minimum of training)" \
  '[[ -n "$loading" ]] && python3 -c "import sys; sys.exit(0 if $wall <= max(3.0, $loading + 1.0) + 2.5 else 1)"'
err="$("$cli" reconstruct "$lego" --out "$tmp/x.ply" --time soon 2>&1)"; rc=$?
check "bad --time exits 1 naming the option" '[[ $rc -eq 1 ]] && grep -q -- "--time: expected a positive duration" <<<"$err"'

# --time with --iterations: whichever end comes first (here the iterations, long before 10 minutes).
"$cli" reconstruct "$lego" --out "$tmp/ti.ply" --time 10m --iterations 150 "${common[@]}" >"$tmp/ti.out" 2>"$tmp/ti.log"; rc=$?
check "reconstruct --time 10m --iterations 150 ends at iteration 150, at 100% of its schedule" \
  '[[ $rc -eq 0 ]] && grep -qE "iteration 150 \(100%\) .* 0 s left" "$tmp/ti.log" && [[ $(json_number "$tmp/ti.ply.eval.json" iterations) -eq 150 ]]'

# Density control's opacity thresholds: pruning at 0.3 (reset to 0.5) leaves fewer Gaussians than
# 3DGS's 0.005 after the same 600 iterations (one densification, at 200).
for run in "d|" "p|--prune-opacity 0.3 --opacity-reset 0.5"; do
  # shellcheck disable=SC2086
  "$cli" -q reconstruct "$lego" --out "$tmp/${run%%|*}.ply" --iterations 600 ${run#*|} "${common[@]}" >/dev/null 2>&1
done
g_default=$(json_number "$tmp/d.ply.eval.json" gaussians); g_pruned=$(json_number "$tmp/p.ply.eval.json" gaussians)
check "--prune-opacity 0.3 ends with fewer Gaussians ($g_pruned) than the default ($g_default)" '(( g_pruned < g_default ))'
for bad in "--prune-opacity 2|--prune-opacity" "--opacity-reset 0|--opacity-reset" \
           "--prune-opacity 0.1 --opacity-reset 0.05|--opacity-reset 0.05 must exceed --prune-opacity 0.1"; do
  args="${bad%%|*}" expect="${bad#*|}"
  # shellcheck disable=SC2086
  err="$("$cli" reconstruct "$lego" --out "$tmp/x.ply" $args 2>&1)"; rc=$?
  check "bad $args exits non-zero naming the option" '[[ $rc -ne 0 ]] && grep -q -- "$expect" <<<"$err" && [[ ! -e "$tmp/x.ply" ]]'
done

err="$("$cli" reconstruct "$tmp/no-such-dataset" --out "$tmp/x.ply" 2>&1)"; rc=$?
check "missing dataset exits 1 naming it" '[[ $rc -eq 1 ]] && grep -q "no-such-dataset" <<<"$err" && [[ ! -e "$tmp/x.ply" ]]'
err="$("$cli" reconstruct "$lego" --out "$tmp/x.ply" --background 2,0,0 2>&1)"; rc=$?
check "bad --background exits 1 naming the option" '[[ $rc -eq 1 ]] && grep -q -- "--background" <<<"$err"'
err="$("$cli" eval "$tmp/a.ply" "$lego" --split nope 2>&1)"; rc=$?
check "bad --split exits 1" '[[ $rc -eq 1 ]] && grep -qi "split" <<<"$err"'
exit $((failures > 0))
