#!/usr/bin/env bash
# Regenerates the seed corpora of the targets that read phm's own model files and the binary
# formats (fuzz/README.md). Usage: fuzz/corpus/make_seeds.sh path/to/phm
# Every seed is small (< 16 KB) and valid: written by phm itself (models, .npy) or, for formats phm
# only reads, by the reference writers (numpy, scipy.io, h5py, libsndfile through ctypes) in
# make_binary_seeds.py. Deterministic: fixed seeds, fixed durations.
set -euo pipefail
phm="$(realpath "$1")"
here="$(cd "$(dirname "$0")" && pwd)"
repo="$here/../.."
work="$(mktemp -d)"
trap 'rm -rf "$work"' EXIT
cd "$work"

"$phm" simulate --mode M0 --duration 20 --out sim.csv --quiet
"$phm" features --in sim.csv --column alpha --window 200 --out feat.csv --quiet
"$phm" features --in sim.csv --column alpha --window 200 --out "$here/npy/features.npy" --quiet

# Health indicators (phm gmm fit writes a phm.health.gmm_nll document) for every covariance type.
mkdir -p "$here/json_indicators" "$here/json_gmm" "$here/json_rul"
"$phm" gmm fit --in feat.csv --components 1 --out "$here/json_indicators/gmm_full.json" --quiet
"$phm" gmm fit --in feat.csv --columns rms std --components 2 --covariance diag --standardize --force \
  --out "$here/json_indicators/gmm_diag_standardized.json" --quiet
"$phm" gmm fit --in feat.csv --columns rms peak_to_peak --components 2 --covariance spherical --force \
  --out "$here/json_indicators/gmm_spherical.json" --quiet
"$phm" gmm fit --in feat.csv --columns rms peak_to_peak --components 2 --covariance tied --force \
  --out "$here/json_indicators/gmm_tied.json" --quiet

# RUL models (phm rul fit, format phm.rul.cli) for every model kind and the Mahalanobis indicator.
fleet="$repo/tests/data/fleet/fleet_table.csv"
for m in linear exponential weibull similarity particle_filter; do
  "$phm" rul fit --in "$fleet" --time-column cycle --model "$m" --samples 200 --out "$here/json_rul/$m.json" --quiet
done
"$phm" rul fit --in "$fleet" --time-column cycle --model exponential --indicator mahalanobis --samples 200 \
  --out "$here/json_rul/mahalanobis.json" --quiet

# The bare mixtures inside the indicator files, and the Mahalanobis indicator inside a RUL model.
/usr/bin/python3 - "$here" <<'PY'
import json, sys, pathlib
here = pathlib.Path(sys.argv[1])
for f in sorted((here / "json_indicators").glob("gmm_*.json")):
    doc = json.loads(f.read_text())
    (here / "json_gmm" / f.name).write_text(json.dumps(doc["gmm"], indent=1) + "\n")
rul = json.loads((here / "json_rul" / "mahalanobis.json").read_text())
(here / "json_indicators" / "mahalanobis.json").write_text(
    json.dumps(rul["estimator"]["indicator"]["health"], indent=1) + "\n")
PY
cd "$here" && /usr/bin/python3 make_binary_seeds.py
