#!/usr/bin/env bash
# One arm x seed of the tracking safe-RL comparison: train, then fly the final model on the
# held-out scenarios (staircase, figure8; seed 0) and 30 task draws (seeds 1,000,000+).
#   experiments/saferl_tracking/run.sh ARM SEED      (ARM: shield | band_free | noshield | lagrangian)
# Writes runs/saferl_track_ARM_sSEED/ and, in experiments/saferl_tracking/results/eval/,
# ARM_sSEED_{staircase,figure8}_s0.json and ARM_sSEED_distribution_s1000000.json.
set -euo pipefail
arm=$1; seed=$2
here=experiments/saferl_tracking
out=runs/saferl_track_${arm}_s${seed}
evals=$here/results/eval
mkdir -p "$evals"
python scripts/train_ppo.py --config "$here/$arm.yaml" --seed "$seed" --out "$out" --no-progress
head=ppo-shield; [ "$arm" = shield ] || [ "$arm" = band_free ] && head=ppo+shield  # fly as trained
for scenario in staircase figure8; do
  python scripts/evaluate.py --controller "$head:$out/model.zip" --scenario "$scenario" --seed 0 \
      --json "$evals/${arm}_s${seed}_${scenario}_s0.json"
done
python scripts/evaluate.py --controller "$head:$out/model.zip" --distribution 30 --seed 1000000 \
    --json "$evals/${arm}_s${seed}_distribution_s1000000.json"
