#!/usr/bin/env bash
# Regenerates the shipped data exactly: the same bytes on every run and on any x86-64 machine
# whose CPU has AVX2 and FMA (x86-64-v3), with Debian 12's compiler and libraries
# (docs/development.md "Determinism"): datasets/train.h5 and datasets/heldout.h5 from
# simulated, auto-labelled games, then models/default.h5 (+ its training curve), models/default.reference.csv (the model's outputs on
# every held-out row, from an independent numpy forward pass) and the held-out evaluation.
#
#   scripts/make-datasets.sh [BIN_DIR]        # BIN_DIR holds soty-record, soty-label, soty-train
#                                             # (default: build/bin)
#
# The settings below are the documented ones (datasets/README.md, models/README.md); the
# regression tests tests/integration/default_model_test.cpp and retrain_slow_test.cpp hold
# the figures they give. Change them only together with those files.
set -euo pipefail

ROOT=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
BIN=$(cd "${1:-$ROOT/build/bin}" && pwd)
PY=/usr/bin/python3  # Debian's, with h5py and numpy
# The nn kernel variant that trains the model, pinned: the shipped model is what the x86-64-v3
# (AVX2+FMA) and x86-64-v4 (AVX-512) variants both give for the default net, bit for bit
# (measured; tests/nn/kernel_variant_test.cpp); the baseline x86-64
# variant differs in the last bits of the weights. On a CPU without AVX2+FMA the script stops
# at soty-train fit (exit 2) unless SOTY_NN_KERNEL=x86-64 is set, which gives another model.
export SOTY_NN_KERNEL=${SOTY_NN_KERNEL:-x86-64-v3}

TRAIN_GAMES=6
TRAIN_SEED=1
HELDOUT_GAMES=2
HELDOUT_SEED=2
MINUTES=5
NONE_RATIO=1
FIT_SEED=1

for app in soty-record soty-label soty-train; do
  [[ -x "$BIN/$app" ]] || { echo "make-datasets.sh: $BIN/$app not found (build it, or pass BIN_DIR)" >&2; exit 2; }
done

TMP=$(mktemp -d "${TMPDIR:-/tmp}/soty-make-datasets.XXXXXX")
trap 'rm -rf "$TMP"' EXIT
start=$(date +%s)

make_set() {  # name games seed
  local name=$1 games=$2 seed=$3
  echo "== $name: $games games of $MINUTES min, seed $seed"
  # Relative paths from a fixed directory: the dataset's notes name the logs as given, and
  # must not carry the random name of the temporary directory.
  (
    cd "$TMP"
    "$BIN/soty-record" -q sim --games "$games" --minutes "$MINUTES" --seed "$seed" --out "$name"
    "$BIN/soty-label" auto "$name"/game-???.h5
    "$BIN/soty-train" dataset "$name"/game-???.h5 --out "$name.h5" \
      --none-ratio "$NONE_RATIO" --seed "$seed"
  )
}

make_set train "$TRAIN_GAMES" "$TRAIN_SEED"
make_set heldout "$HELDOUT_GAMES" "$HELDOUT_SEED"
mkdir -p "$ROOT/datasets" "$ROOT/models"
cd "$ROOT"  # relative paths below too, so no file depends on where the checkout lives
mv "$TMP/train.h5" "datasets/train.h5"
mv "$TMP/heldout.h5" "datasets/heldout.h5"

echo "== fit models/default.h5 (seed $FIT_SEED, defaults otherwise)"
"$BIN/soty-train" fit "datasets/train.h5" --out "models/default.h5" --seed "$FIT_SEED" --overwrite

echo "== reference outputs on the held-out rows -> models/default.reference.csv"
"$PY" - models/default.h5 datasets/heldout.h5 models/default.reference.csv <<'PYEOF'
import sys
import h5py
import numpy as np

model_path, dataset_path, out_path = sys.argv[1:4]
with h5py.File(dataset_path, "r") as f:
    X = f["X"][:]
    y = f["y"][:]
with h5py.File(model_path, "r") as f:
    a = float(f.attrs["slope"])
    x = (X - f["normalizer/mean"][:]) / f["normalizer/scale"][:]
    for l in range(len(f["layer_sizes"]) - 1):
        g = f[f"layers/{l}"]
        x = 1.0 / (1.0 + np.exp(-a * (x @ g["weights"][:].T + g["bias"][:])))
with open(out_path, "w") as out:
    out.write("row,label,sweep_ball,block\n")
    for i in range(len(y)):
        out.write(f"{i},{int(y[i])},{x[i, 0]:.17g},{x[i, 1]:.17g}\n")
PYEOF

echo "== held-out evaluation"
"$BIN/soty-train" evaluate "models/default.h5" "datasets/heldout.h5"
"$BIN/soty-train" evaluate "models/default.h5" "datasets/heldout.h5" --json \
  > "$TMP/heldout.json"
cat "$TMP/heldout.json"; echo
echo "== done in $(( $(date +%s) - start )) s"
du -b datasets/*.h5 models/default.*
sha256sum datasets/*.h5 models/default.h5 models/default.reference.csv
