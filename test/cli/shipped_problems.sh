#!/usr/bin/env bash
# The shipped example problems (config/problems/*.yaml) that plan today keep
# planning: each exits 0 from vertebra-solve (dense success) and its report.json
# has every dense family within its tolerance and no NaN. The ones that do not
# converge today are listed in KNOWN_FAILING with what they end with; they are
# not solved here (config/problems/README.md, "Shipped examples"). A new problem
# file must be put in one of the two lists, so none is forgotten.
# Usage: shipped_problems.sh BIN_DIR SRC_DIR
set -u
BIN_DIR=$1
SRC_DIR=$2
SOLVE="$BIN_DIR/vertebra-solve"
TMP=$(mktemp -d)
trap 'rm -rf "$TMP"' EXIT
failures=0
fail() { echo "FAIL: $*" >&2; failures=$((failures + 1)); }

PLANNING="bound gallop pace pronk stand trot walk terrain_flat terrain_chimney terrain_slope"
declare -A KNOWN_FAILING=(
  [terrain_gap]="gallop across the gap: a hind foot ends in the gap (friction 175 N)"
  [terrain_block]="trot over the block: dynamics 0.24 m/s^2 after 48 outer iterations"
  [terrain_stairs]="trot up the stairs: leg joint torque 0.025 N m over after 48 outer iterations"
  [terrain_height_map]="trot over the mound: dynamics 1.9e-4 m/s^2 after 60 outer iterations"
)

for f in "$SRC_DIR"/config/problems/*.yaml; do
  name=$(basename "$f" .yaml)
  [[ $name == gaits ]] && continue
  if [[ " $PLANNING " != *" $name "* && -z "${KNOWN_FAILING[$name]+x}" ]]; then
    fail "$name.yaml is in neither list of test/cli/shipped_problems.sh"
  fi
done

for name in $PLANNING; do
  f="$SRC_DIR/config/problems/$name.yaml"
  [[ -f $f ]] || { fail "$name: $f is missing"; continue; }
  out="$TMP/$name"
  timeout 300 "$SOLVE" --config "$f" --out "$out" >"$TMP/$name.log" 2>&1
  code=$?
  if [[ $code -ne 0 ]]; then
    fail "$name: vertebra-solve exit $code, expected 0:"
    tail -2 "$TMP/$name.log" | sed 's/^/    /' >&2
    continue
  fi
  if ! python3 - "$out/report.json" "$name" <<'EOF'
import json, math, sys
text = open(sys.argv[1]).read()
if 'NaN' in text or 'Infinity' in text:
    sys.exit(sys.argv[2] + ': report.json holds NaN or Infinity')
r = json.loads(text)
if r.get('status') != 'success' or r.get('success') is not True:
    sys.exit('%s: status %r' % (sys.argv[2], r.get('status')))
bad = [k for k, v in r['dense'].items()
       if isinstance(v, dict) and 'max' in v and not (math.isfinite(v['max']) and v['max'] <= v['tolerance'])]
if bad:
    sys.exit('%s: dense families beyond tolerance: %s' % (sys.argv[2], bad))
print('ok: %s plans (%s outer, %s inner iterations), %d dense families within tolerance' % (
    sys.argv[2], r['iterations']['outer'], r['iterations']['inner'],
    sum(1 for v in r['dense'].values() if isinstance(v, dict) and 'max' in v)))
EOF
  then
    fail "$name: report.json check"
  fi
done
for name in "${!KNOWN_FAILING[@]}"; do echo "known failing, not solved: $name (${KNOWN_FAILING[$name]})"; done

if [[ $failures -ne 0 ]]; then
  echo "$failures failures" >&2
  exit 1
fi
exit 0
