stages:
  bench_env:
    cmd: python -m stages.bench_env
    deps:
      - pipeline/bench.py
      - pipeline/env.py
      - pipeline/sim.py
      - pipeline/assets/onelegjump.xml
    params:
      - env
      - bench
    metrics:
      - reports/bench_env.json:
          cache: false
