# Session 41 probe: hard switching (or VAR=rl COR=DIR) on probe seeds (SEEDS, default 201 202 203) x 100, nominal /
# five jumps / Table 2, with transitions.KEY=VALUE overrides on BASE (default params.yaml).
# usage: bash docs/probes/2026-12-22_s41_guard_variants.sh CONTROLLER settle_min_time=0.8 ...
c=$1; shift; VAR=${VAR:-hard}; SEEDS=${SEEDS:-"201 202 203"}
P=$(mktemp --suffix .yaml)
python - $P "${BASE:-params.yaml}" "$@" <<'PY'
import sys, yaml
raw = yaml.safe_load(open(sys.argv[2]))
for kv in sys.argv[3:]:
    k, v = kv.split("="); raw["transitions"][k] = yaml.safe_load(v)
yaml.safe_dump(raw, open(sys.argv[1], "w"), sort_keys=False)
PY
cor=""; [ -n "$COR" ] && cor="--corrector $COR"
for extra in "" "--cycles 5" "--disturb table2"; do r=""; t=0; for s in $SEEDS; do jump evaluate --controller $c --variant $VAR $cor --episodes 100 --seed $s $extra --params $P --out $P.json >/dev/null || echo FAIL; r="$r $(python -c "import json;d=json.load(open('$P.json'));print(d['success_rate'])")"; done; echo "$VAR $c $* [${extra:-nominal}]:$r"; done
