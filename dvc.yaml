stages:
  bench_env:
    cmd: python -m stages.bench_env
    deps:
      - pipeline/__init__.py
      - pipeline/assets/onelegjump.xml
      - pipeline/bench.py
      - pipeline/config
      - pipeline/control
      - pipeline/corrector
      - pipeline/data
      - pipeline/envs
      - pipeline/errors.py
      - pipeline/experts
      - pipeline/io
      - pipeline/robot
      - pipeline/sim
      - pipeline/task
      - stages/bench_env.py
    params:
      - env
      - bench
    metrics:
      - reports/bench_env.json:
          cache: false

  bench_ppo:
    cmd: python -m stages.bench_ppo
    deps:
      - pipeline/__init__.py
      - pipeline/assets/onelegjump.xml
      - pipeline/bench.py
      - pipeline/config
      - pipeline/control
      - pipeline/corrector
      - pipeline/data
      - pipeline/envs
      - pipeline/errors.py
      - pipeline/experts
      - pipeline/io
      - pipeline/robot
      - pipeline/sim
      - pipeline/task
      - stages/bench_ppo.py
      - models/release/pushoff
      - models/release/flight
      - models/release/landing
    params:
      - env
      - train.ppo
      - phases
      - corrector.net
      - corrector.rl
    metrics:
      - reports/bench_ppo.json:
          cache: false

  train_pushoff_crouch:
    cmd: python -m stages.train_expert pushoff pushoff_crouch
    deps:
      - pipeline/__init__.py
      - pipeline/assets/onelegjump.xml
      - pipeline/config
      - pipeline/control
      - pipeline/envs
      - pipeline/errors.py
      - pipeline/experts
      - pipeline/io
      - pipeline/robot
      - pipeline/sim
      - pipeline/task
      - stages/train_expert.py
    params:
      - disturbance
      - seed
      - profile
      - env
      - phases.pushoff
      - phases.success
      - transitions.takeoff_foot_clearance
      - transitions.takeoff_min_vz
      - train
    outs:
      - models/experts/pushoff_crouch
    plots:
      - reports/curves/pushoff_crouch.csv:
          cache: false
          x: timesteps
          y: reward_norm

  train_flight:
    cmd: python -m stages.train_expert flight
    deps:
      - pipeline/__init__.py
      - pipeline/assets/onelegjump.xml
      - pipeline/config
      - pipeline/control
      - pipeline/envs
      - pipeline/errors.py
      - pipeline/experts
      - pipeline/io
      - pipeline/robot
      - pipeline/sim
      - pipeline/task
      - stages/train_expert.py
      - models/experts/pushoff_crouch
    params:
      - disturbance
      - seed
      - profile
      - env
      - phases.flight
      - phases.success
      - transitions.takeoff_foot_clearance
      - transitions.takeoff_min_vz
      - train
      - phases.pushoff
    outs:
      - models/experts/flight
    plots:
      - reports/curves/flight.csv:
          cache: false
          x: timesteps
          y: reward_norm

  train_landing:
    cmd: python -m stages.train_expert landing
    deps:
      - pipeline/__init__.py
      - pipeline/assets/onelegjump.xml
      - pipeline/config
      - pipeline/control
      - pipeline/envs
      - pipeline/errors.py
      - pipeline/experts
      - pipeline/io
      - pipeline/robot
      - pipeline/sim
      - pipeline/task
      - stages/train_expert.py
      - models/experts/flight
    params:
      - seed
      - profile
      - env
      - phases.landing
      - phases.success
      - train
      - phases.flight
      - transitions.landing_prep_height
      - transitions.takeoff_foot_clearance
    outs:
      - models/experts/landing
    plots:
      - reports/curves/landing.csv:
          cache: false
          x: timesteps
          y: reward_norm

  train_pushoff:
    cmd: python -m stages.train_pushoff
    deps:
      - pipeline/__init__.py
      - pipeline/assets/onelegjump.xml
      - pipeline/config
      - pipeline/control
      - pipeline/envs
      - pipeline/errors.py
      - pipeline/experts
      - pipeline/io
      - pipeline/robot
      - pipeline/sim
      - pipeline/task
      - stages/__init__.py
      - stages/train_expert.py
      - stages/train_pushoff.py
      - models/experts/pushoff_crouch
      - models/experts/flight
      - models/experts/landing
    params:
      - disturbance
      - seed
      - profile
      - env
      - phases
      - train
      - transitions
      - repeat
    outs:
      - models/experts/pushoff
    plots:
      - reports/curves/pushoff.csv:
          cache: false
          x: timesteps
          y: reward_norm

  train_robust:
    cmd: python -m stages.train_robust
    deps:
      - pipeline/__init__.py
      - pipeline/assets/onelegjump.xml
      - pipeline/config
      - pipeline/control
      - pipeline/envs
      - pipeline/errors.py
      - pipeline/experts
      - pipeline/io
      - pipeline/robot
      - pipeline/sim
      - pipeline/task
      - stages/__init__.py
      - stages/train_expert.py
      - stages/train_robust.py
      - models/experts/pushoff
      - models/experts/flight
      - models/experts/landing
    params:
      - robust
      - disturbance
      - seed
      - profile
      - env
      - phases
      - train
      - transitions
      - repeat
    outs:
      - models/chain/pushoff
      - models/chain/flight
      - models/chain/landing
    plots:
      - reports/curves/chain_pushoff.csv:
          cache: false
          x: timesteps
          y: reward_norm
      - reports/curves/chain_flight.csv:
          cache: false
          x: timesteps
          y: reward_norm
      - reports/curves/chain_landing.csv:
          cache: false
          x: timesteps
          y: reward_norm

  eval_experts:
    cmd: python -m stages.eval_experts
    deps:
      - pipeline/__init__.py
      - pipeline/assets/onelegjump.xml
      - pipeline/config
      - pipeline/envs
      - pipeline/errors.py
      - pipeline/experts
      - pipeline/io
      - pipeline/robot
      - pipeline/sim
      - pipeline/task
      - stages/eval_experts.py
      - models/chain/pushoff
      - models/chain/flight
      - models/chain/landing
    params:
      - robust
      - disturbance
      - seed
      - phases
      - env
      - transitions
      - repeat
      - eval_experts
    metrics:
      - reports/experts.json:
          cache: false

  harvest:
    cmd: python -m stages.harvest
    deps:
      - pipeline/__init__.py
      - pipeline/assets/onelegjump.xml
      - pipeline/config
      - pipeline/control
      - pipeline/data
      - pipeline/errors.py
      - pipeline/experts
      - pipeline/robot
      - pipeline/sim
      - pipeline/task
      - stages/harvest.py
      - models/chain/pushoff
      - models/chain/flight
      - models/chain/landing
    params:
      - seed
      - profile
      - env
      - phases
      - transitions
      - harvest
      - corrector.teacher
    outs:
      - data/transitions

  search_teacher:
    cmd: python -m stages.search_teacher
    deps:
      - pipeline/__init__.py
      - pipeline/assets/onelegjump.xml
      - pipeline/config
      - pipeline/control
      - pipeline/corrector
      - pipeline/data
      - pipeline/errors.py
      - pipeline/experts
      - pipeline/robot
      - pipeline/sim
      - pipeline/task
      - stages/search_teacher.py
      - models/chain/pushoff
      - models/chain/flight
      - models/chain/landing
    params:
      - profile
      - env
      - phases
      - transitions
      - disturbance
      - corrector.search
      - corrector.net.max_correction
      - corrector.rl.disturb_scale
    outs:
      - data/search

  train_corrector_bc:
    cmd: python -m stages.train_corrector_bc
    deps:
      - pipeline/__init__.py
      - pipeline/assets/onelegjump.xml
      - pipeline/config
      - pipeline/control
      - pipeline/corrector
      - pipeline/data
      - pipeline/envs
      - pipeline/errors.py
      - pipeline/experts
      - pipeline/io
      - pipeline/robot
      - pipeline/sim
      - pipeline/task
      - stages/train_corrector_bc.py
      - data/transitions
      - data/search
      - models/chain/pushoff
      - models/chain/flight
      - models/chain/landing
    params:
      - seed
      - profile
      - corrector.net
      - corrector.bc
      - corrector.teacher
      - corrector.windows
      - corrector.first_cycle_only
    outs:
      - models/corrector/bc
    metrics:
      - reports/corrector_bc.json:
          cache: false
    plots:
      - reports/curves/corrector_bc.csv:
          cache: false
          x: epoch
          y: val_loss

  train_corrector_rl:
    cmd: python -m stages.train_corrector_rl
    deps:
      - pipeline/__init__.py
      - pipeline/assets/onelegjump.xml
      - pipeline/config
      - pipeline/control
      - pipeline/corrector
      - pipeline/data
      - pipeline/envs
      - pipeline/errors.py
      - pipeline/experts
      - pipeline/io
      - pipeline/robot
      - pipeline/sim
      - pipeline/task
      - stages/train_corrector_rl.py
      - models/corrector/bc
      - models/chain/pushoff
      - models/chain/flight
      - models/chain/landing
    params:
      - profile
      - env
      - phases
      - transitions
      - disturbance
      - corrector
    outs:
      - models/corrector/rl
    plots:
      - reports/curves/corrector_rl.csv:
          cache: false
          x: timesteps
          y: reward_norm

  evaluate:
    cmd: python -m stages.evaluate
    deps:
      - pipeline/__init__.py
      - pipeline/assets/onelegjump.xml
      - pipeline/config
      - pipeline/control
      - pipeline/corrector
      - pipeline/data
      - pipeline/errors.py
      - pipeline/evaluation
      - pipeline/experts
      - pipeline/io
      - pipeline/robot
      - pipeline/sim
      - pipeline/task
      - stages/evaluate.py
      - models/chain/pushoff
      - models/chain/flight
      - models/chain/landing
      - models/corrector/bc
      - models/corrector/rl
    params:
      - env
      - phases
      - transitions
      - disturbance
      - corrector.teacher
      - corrector.search
      - corrector.net.max_correction
      - evaluate
    outs:
      - reports/trajectories.npz
    metrics:
      - reports/metrics.json:
          cache: false

  evaluate_ablation:
    cmd: python -m stages.evaluate ablation
    deps:
      - pipeline/__init__.py
      - pipeline/assets/onelegjump.xml
      - pipeline/config
      - pipeline/control
      - pipeline/corrector
      - pipeline/data
      - pipeline/errors.py
      - pipeline/evaluation
      - pipeline/experts
      - pipeline/io
      - pipeline/robot
      - pipeline/sim
      - pipeline/task
      - stages/evaluate.py
      - models/release/nominal
    params:
      - env
      - phases
      - transitions
      - disturbance
      - corrector.teacher
      - corrector.search
      - corrector.net.max_correction
      - evaluate
      - ablation
    metrics:
      - reports/ablation.json:
          cache: false

  sweep:
    cmd: python -m stages.evaluate sweep
    deps:
      - pipeline/__init__.py
      - pipeline/assets/onelegjump.xml
      - pipeline/config
      - pipeline/control
      - pipeline/corrector
      - pipeline/data
      - pipeline/errors.py
      - pipeline/evaluation
      - pipeline/experts
      - pipeline/io
      - pipeline/robot
      - pipeline/sim
      - pipeline/task
      - stages/evaluate.py
      - models/chain/pushoff
      - models/chain/flight
      - models/chain/landing
      - models/corrector/bc
      - models/corrector/rl
    params:
      - env
      - phases
      - transitions
      - disturbance
      - corrector.teacher
      - corrector.search
      - corrector.net.max_correction
      - evaluate.max_time
      - evaluate.corrector_windows
      - sweep
    outs:
      - reports/sweep.json:
          cache: false

  report:
    cmd: python -m stages.report
    deps:
      - pipeline/__init__.py
      - pipeline/assets/onelegjump.xml
      - pipeline/config
      - pipeline/control
      - pipeline/corrector
      - pipeline/data
      - pipeline/envs
      - pipeline/errors.py
      - pipeline/evaluation
      - pipeline/experts
      - pipeline/io
      - pipeline/reporting
      - pipeline/robot
      - pipeline/sim
      - pipeline/task
      - stages/report.py
      - reports/metrics.json
      - reports/sweep.json
      - reports/experts.json
      - reports/ablation.json
      - reports/trajectories.npz
      - models/chain/pushoff
      - models/chain/flight
      - models/chain/landing
      - models/corrector/bc
      - models/corrector/rl
    params:
      - env
      - phases
      - transitions
      - disturbance
      - corrector.teacher
      - corrector.search
      - corrector.net.max_correction
      - sweep
      - report
      - ablation
      - robust
    outs:
      - reports/report.md:
          cache: false
      - reports/results.md:
          cache: false
      - reports/figures:
          cache: false
