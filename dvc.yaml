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

  train:
    foreach: [pushoff, flight, landing]
    do:
      cmd: python -m stages.train_expert ${item}
      deps:
        - stages/train_expert.py
        - pipeline/experts.py
        - pipeline/env.py
        - pipeline/sim.py
        - pipeline/phases.py
        - pipeline/rewards.py
        - pipeline/state.py
        - pipeline/assets/onelegjump.xml
      params:
        - seed
        - profile
        - env
        - phases.${item}
        - phases.success
        - train
      outs:
        - models/experts/${item}
      plots:
        - reports/curves/${item}.csv:
            cache: false
            x: timesteps
            y: reward_norm

  eval_experts:
    cmd: python -m stages.eval_experts
    deps:
      - stages/eval_experts.py
      - pipeline/eval_expert.py
      - models/experts/pushoff
      - models/experts/flight
      - models/experts/landing
    params:
      - seed
      - phases
    metrics:
      - reports/experts.json:
          cache: false
