#!/usr/bin/env bash
# Specification of scripts/plot-run on the synthetic runs in fixtures/plot_run/ (two methods, two
# seeds each, three tasks; the mtrf runs have two robots, eval lines every 2000 steps).
# usage: plot_run_test.sh SOURCE_DIR
#
# Each PNG must be a PNG (signature and IHDR), of the stated size, and show data: at least 0.5 %
# of its pixels coloured (r, g, b not all equal). Axes, grid, titles and the key of an empty plot
# are grey only, and their coloured key samples cover < 0.1 %.
set -euo pipefail

src=${1:?usage: plot_run_test.sh SOURCE_DIR}
plot="$src/scripts/plot-run"
fixtures="$src/tests/host_learner/fixtures/plot_run"
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
failures=0
fail() { echo "FAIL: $*" >&2; failures=$((failures + 1)); }

# check_png FILE WIDTH HEIGHT: signature, IHDR size, coloured fraction (decoded with zlib only).
check_png() {
  local f=$1 w=$2 h=$3 out
  [ -f "$f" ] || { fail "$f was not written"; return; }
  if ! out=$(python3 - "$f" "$w" "$h" <<'PY'
import struct, sys, zlib
path, want_w, want_h = sys.argv[1], int(sys.argv[2]), int(sys.argv[3])
data = open(path, "rb").read()
if data[:8] != b"\x89PNG\r\n\x1a\n":
    sys.exit(f"{path}: no PNG signature")
if len(data) < 5000:
    sys.exit(f"{path}: only {len(data)} bytes")
at, chunks = 8, {}
while at < len(data):
    n, kind = struct.unpack(">I4s", data[at:at + 8])
    chunks.setdefault(kind, []).append(data[at + 8:at + 8 + n])
    at += 12 + n
w, h, depth, ctype = struct.unpack(">IIBB", chunks[b"IHDR"][0][:10])
if (w, h) != (want_w, want_h):
    sys.exit(f"{path}: {w} x {h}, expected {want_w} x {want_h}")
if depth != 8 or ctype not in (2, 3, 6):
    sys.exit(f"{path}: bit depth {depth}, colour type {ctype}: the check reads 8-bit RGB(A) or palette")
bpp = {2: 3, 3: 1, 6: 4}[ctype]
raw = zlib.decompress(b"".join(chunks[b"IDAT"]))
palette = chunks.get(b"PLTE", [b""])[0]
stride, prev, coloured = w * bpp, bytearray(w * bpp), 0
for y in range(h):
    ftype, line = raw[y * (stride + 1)], bytearray(raw[y * (stride + 1) + 1:(y + 1) * (stride + 1)])
    for i in range(stride):
        a = line[i - bpp] if i >= bpp else 0
        b, c = prev[i], prev[i - bpp] if i >= bpp else 0
        if ftype == 1: line[i] = (line[i] + a) & 255
        elif ftype == 2: line[i] = (line[i] + b) & 255
        elif ftype == 3: line[i] = (line[i] + (a + b) // 2) & 255
        elif ftype == 4:
            p = a + b - c
            pa, pb, pc = abs(p - a), abs(p - b), abs(p - c)
            line[i] = (line[i] + (a if pa <= pb and pa <= pc else b if pb <= pc else c)) & 255
    for x in range(w):
        if ctype == 3:
            r, g, bl = palette[3 * line[x]:3 * line[x] + 3]
        else:
            r, g, bl = line[x * bpp:x * bpp + 3]
        coloured += not (r == g == bl)
    prev = line
frac = coloured / (w * h)
if frac < 0.005:
    sys.exit(f"{path}: only {100 * frac:.2f} % of the pixels are coloured: no data drawn")
print(f"{path}: {w} x {h}, {len(data)} bytes, {100 * frac:.1f} % coloured")
PY
  ); then
    fail "$out"
  else
    echo "ok: $out"
  fi
}

# 1. A run with eval lines and two robots: all three plots; transitions has three panels (2 x 2).
cp -r "$fixtures/mtrf_seed0" "$work/run"
"$plot" "$work/run" >/dev/null || fail "plot-run exited $? on the eval run"
check_png "$work/run/plots/success.png" 1000 600
check_png "$work/run/plots/task_frequency.png" 1000 600
check_png "$work/run/plots/transitions.png" 1120 960

# 2. No eval lines (success from a moving window over phases), one robot, and a torn last line as
#    left by a trainer killed mid-write: plotted, the torn line reported and skipped.
mkdir -p "$work/phases_only"
grep -v '"type":"eval"' "$fixtures/reset_free_sac_seed0/metrics.jsonl" >"$work/phases_only/metrics.jsonl"
printf '{"type":"phase","robot":"pinc' >>"$work/phases_only/metrics.jsonl"
if ! "$plot" --window 10 "$work/phases_only" >/dev/null 2>"$work/stderr"; then
  fail "plot-run failed on the phase-only run: $(cat "$work/stderr")"
fi
grep -q "skipped 1 unparsable line" "$work/stderr" || fail "torn line not reported: $(cat "$work/stderr")"
check_png "$work/phases_only/plots/success.png" 1000 600
check_png "$work/phases_only/plots/task_frequency.png" 1000 600
check_png "$work/phases_only/plots/transitions.png" 560 480

# 3. --compare: one file per task, mean and min-max band per method over its two seeds.
"$plot" --compare "$work/compare" "$fixtures"/mtrf_seed{0,1} "$fixtures"/reset_free_sac_seed{0,1} \
  >/dev/null || fail "plot-run --compare exited $?"
for task in grasp fill_drawer pull_open; do check_png "$work/compare/success_$task.png" 1000 600; done
written=("$work/compare"/*)
[ ${#written[@]} -eq 3 ] || fail "--compare wrote ${written[*]}"
[ ! -e "$fixtures/mtrf_seed0/plots" ] || fail "--compare wrote into a run directory"
# --training: the same runs' training phases (moving window), although they have eval lines.
"$plot" --compare "$work/compare_training" --training "$fixtures"/mtrf_seed{0,1} \
  "$fixtures"/reset_free_sac_seed{0,1} >/dev/null || fail "plot-run --compare --training exited $?"
for task in grasp fill_drawer pull_open; do
  check_png "$work/compare_training/training_$task.png" 1000 600
done
written=("$work/compare_training"/*)
[ ${#written[@]} -eq 3 ] || fail "--compare --training wrote ${written[*]}"
cmp -s "$work/compare/success_grasp.png" "$work/compare_training/training_grasp.png" &&
  fail "--training drew the evaluation curves"

# 4. Refusals: exit 2 and a message naming the directory.
mkdir -p "$work/empty"
if "$plot" "$work/empty" 2>"$work/stderr"; then fail "accepted a directory without metrics.jsonl"; fi
grep -q "no metrics.jsonl in '$work/empty'" "$work/stderr" || fail "message: $(cat "$work/stderr")"
if "$plot" --compare "$work/c2" "$work/phases_only" 2>"$work/stderr"; then
  fail "--compare accepted a run without config.json"
fi
grep -q "no config.json in '$work/phases_only'" "$work/stderr" || fail "message: $(cat "$work/stderr")"
if "$plot" --training "$fixtures/mtrf_seed0" 2>"$work/stderr"; then
  fail "accepted --training without --compare"
fi
grep -q "training goes with --compare" "$work/stderr" || fail "message: $(cat "$work/stderr")"

if [ "$failures" -ne 0 ]; then
  echo "plot_run_test: $failures failure(s)" >&2
  exit 1
fi
echo "plot_run_test: all checks passed"
