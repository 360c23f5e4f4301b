stages:
  bench_env:
    cmd: python -m stages.bench_env
    deps:
      - pipeline/bench.py
      - pipeline/env.py
      - pipeline/sim.py
      - pipeline/assets/onelegjump.xml
      - pipeline/__init__.py
      - pipeline/banks.py
      - pipeline/composed.py
      - pipeline/config.py
      - pipeline/corrector.py
      - pipeline/corrector_env.py
      - pipeline/corrector_train.py
      - pipeline/datasets.py
      - pipeline/errors.py
      - pipeline/experts.py
      - pipeline/harvest.py
      - pipeline/io.py
      - pipeline/keys.py
      - pipeline/phases.py
      - pipeline/rewards.py
      - pipeline/robot.py
      - pipeline/state.py
      - pipeline/transitions.py
      - stages/bench_env.py
      - pipeline/disturbance.py
      - pipeline/eval_expert.py
    params:
      - env
      - bench
    metrics:
      - reports/bench_env.json:
          cache: false

  bench_ppo:
    cmd: python -m stages.bench_ppo
    deps:
      - pipeline/bench.py
      - pipeline/env.py
      - pipeline/sim.py
      - pipeline/experts.py
      - pipeline/corrector_env.py
      - pipeline/corrector_train.py
      - pipeline/corrector.py
      - pipeline/composed.py
      - models/release
      - pipeline/__init__.py
      - pipeline/banks.py
      - pipeline/config.py
      - pipeline/datasets.py
      - pipeline/errors.py
      - pipeline/harvest.py
      - pipeline/io.py
      - pipeline/keys.py
      - pipeline/phases.py
      - pipeline/rewards.py
      - pipeline/robot.py
      - pipeline/state.py
      - pipeline/transitions.py
      - stages/bench_ppo.py
      - pipeline/assets/onelegjump.xml
      - pipeline/disturbance.py
      - pipeline/eval_expert.py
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
      - stages/train_expert.py
      - pipeline/experts.py
      - pipeline/banks.py
      - pipeline/env.py
      - pipeline/sim.py
      - pipeline/phases.py
      - pipeline/rewards.py
      - pipeline/state.py
      - pipeline/assets/onelegjump.xml
      - pipeline/__init__.py
      - pipeline/composed.py
      - pipeline/config.py
      - pipeline/errors.py
      - pipeline/robot.py
      - pipeline/transitions.py
      - pipeline/disturbance.py
      - pipeline/eval_expert.py
    params:
      - robust
      - disturbance
      - seed
      - profile
      - env
      - phases.pushoff
      - phases.success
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
      - stages/train_expert.py
      - pipeline/experts.py
      - pipeline/banks.py
      - pipeline/env.py
      - pipeline/sim.py
      - pipeline/phases.py
      - pipeline/rewards.py
      - pipeline/state.py
      - pipeline/assets/onelegjump.xml
      - models/experts/pushoff_crouch
      - pipeline/__init__.py
      - pipeline/composed.py
      - pipeline/config.py
      - pipeline/errors.py
      - pipeline/robot.py
      - pipeline/transitions.py
      - pipeline/disturbance.py
      - pipeline/eval_expert.py
    params:
      - robust
      - disturbance
      - seed
      - profile
      - env
      - phases.flight
      - phases.success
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
      - stages/train_expert.py
      - pipeline/experts.py
      - pipeline/banks.py
      - pipeline/env.py
      - pipeline/sim.py
      - pipeline/phases.py
      - pipeline/rewards.py
      - pipeline/state.py
      - pipeline/assets/onelegjump.xml
      - models/experts/flight
      - pipeline/__init__.py
      - pipeline/composed.py
      - pipeline/config.py
      - pipeline/errors.py
      - pipeline/robot.py
      - pipeline/transitions.py
      - pipeline/disturbance.py
      - pipeline/eval_expert.py
    params:
      - seed
      - profile
      - env
      - phases.landing
      - phases.success
      - train
      - phases.flight
      - transitions.landing_prep_height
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
      - stages/train_pushoff.py
      - stages/train_expert.py
      - pipeline/experts.py
      - pipeline/banks.py
      - pipeline/composed.py
      - pipeline/transitions.py
      - pipeline/env.py
      - pipeline/sim.py
      - pipeline/phases.py
      - pipeline/rewards.py
      - pipeline/state.py
      - pipeline/assets/onelegjump.xml
      - models/experts/pushoff_crouch
      - models/experts/flight
      - models/experts/landing
      - pipeline/__init__.py
      - pipeline/config.py
      - pipeline/errors.py
      - pipeline/robot.py
      - stages/__init__.py
      - pipeline/disturbance.py
      - pipeline/eval_expert.py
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
      - models/experts/pushoff
    plots:
      - reports/curves/pushoff.csv:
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
      - pipeline/__init__.py
      - pipeline/banks.py
      - pipeline/composed.py
      - pipeline/config.py
      - pipeline/env.py
      - pipeline/errors.py
      - pipeline/experts.py
      - pipeline/io.py
      - pipeline/phases.py
      - pipeline/rewards.py
      - pipeline/robot.py
      - pipeline/sim.py
      - pipeline/state.py
      - pipeline/transitions.py
      - pipeline/assets/onelegjump.xml
      - pipeline/disturbance.py
    params:
      - robust
      - disturbance
      - seed
      - phases
      - repeat
      - eval_experts
    metrics:
      - reports/experts.json:
          cache: false

  harvest:
    cmd: python -m stages.harvest
    deps:
      - stages/harvest.py
      - pipeline/harvest.py
      - pipeline/composed.py
      - pipeline/transitions.py
      - pipeline/datasets.py
      - pipeline/keys.py
      - models/experts/pushoff
      - models/experts/flight
      - models/experts/landing
      - pipeline/__init__.py
      - pipeline/banks.py
      - pipeline/config.py
      - pipeline/env.py
      - pipeline/errors.py
      - pipeline/experts.py
      - pipeline/phases.py
      - pipeline/rewards.py
      - pipeline/robot.py
      - pipeline/sim.py
      - pipeline/state.py
      - pipeline/assets/onelegjump.xml
      - pipeline/disturbance.py
      - pipeline/eval_expert.py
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
      - stages/search_teacher.py
      - pipeline/search_teacher.py
      - pipeline/composed.py
      - pipeline/transitions.py
      - pipeline/datasets.py
      - models/experts/pushoff
      - models/experts/flight
      - models/experts/landing
      - pipeline/__init__.py
      - pipeline/banks.py
      - pipeline/config.py
      - pipeline/env.py
      - pipeline/errors.py
      - pipeline/experts.py
      - pipeline/harvest.py
      - pipeline/keys.py
      - pipeline/phases.py
      - pipeline/rewards.py
      - pipeline/robot.py
      - pipeline/sim.py
      - pipeline/state.py
      - pipeline/assets/onelegjump.xml
      - pipeline/disturbance.py
      - pipeline/eval_expert.py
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
      - stages/train_corrector_bc.py
      - pipeline/corrector.py
      - pipeline/corrector_train.py
      - pipeline/corrector_env.py
      - pipeline/composed.py
      - data/transitions
      - data/search
      - models/experts/pushoff
      - models/experts/flight
      - models/experts/landing
      - pipeline/__init__.py
      - pipeline/banks.py
      - pipeline/config.py
      - pipeline/datasets.py
      - pipeline/env.py
      - pipeline/errors.py
      - pipeline/experts.py
      - pipeline/harvest.py
      - pipeline/keys.py
      - pipeline/phases.py
      - pipeline/rewards.py
      - pipeline/robot.py
      - pipeline/sim.py
      - pipeline/state.py
      - pipeline/transitions.py
      - pipeline/assets/onelegjump.xml
      - pipeline/disturbance.py
      - pipeline/eval_expert.py
    params:
      - seed
      - profile
      - corrector.net
      - corrector.bc
      - corrector.teacher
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
      - stages/train_corrector_rl.py
      - pipeline/corrector.py
      - pipeline/corrector_train.py
      - pipeline/corrector_env.py
      - pipeline/composed.py
      - pipeline/transitions.py
      - pipeline/rewards.py
      - models/corrector/bc
      - models/experts/pushoff
      - models/experts/flight
      - models/experts/landing
      - pipeline/__init__.py
      - pipeline/banks.py
      - pipeline/config.py
      - pipeline/datasets.py
      - pipeline/env.py
      - pipeline/errors.py
      - pipeline/experts.py
      - pipeline/harvest.py
      - pipeline/keys.py
      - pipeline/phases.py
      - pipeline/robot.py
      - pipeline/sim.py
      - pipeline/state.py
      - pipeline/assets/onelegjump.xml
      - pipeline/disturbance.py
      - pipeline/eval_expert.py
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
      - stages/evaluate.py
      - pipeline/evaluate.py
      - pipeline/search_teacher.py
      - pipeline/composed.py
      - pipeline/corrector.py
      - pipeline/transitions.py
      - models/experts/pushoff
      - models/experts/flight
      - models/experts/landing
      - models/corrector/bc
      - models/corrector/rl
      - pipeline/__init__.py
      - pipeline/banks.py
      - pipeline/config.py
      - pipeline/datasets.py
      - pipeline/env.py
      - pipeline/errors.py
      - pipeline/experts.py
      - pipeline/harvest.py
      - pipeline/io.py
      - pipeline/keys.py
      - pipeline/phases.py
      - pipeline/rewards.py
      - pipeline/robot.py
      - pipeline/sim.py
      - pipeline/state.py
      - pipeline/assets/onelegjump.xml
      - pipeline/disturbance.py
      - pipeline/eval_expert.py
    params:
      - env
      - phases
      - transitions
      - disturbance
      - corrector.teacher
      - corrector.search
      - corrector.net.max_correction
      - evaluate
    metrics:
      - reports/metrics.json:
          cache: false

  sweep:
    cmd: python -m stages.evaluate sweep
    deps:
      - stages/evaluate.py
      - pipeline/evaluate.py
      - pipeline/search_teacher.py
      - pipeline/composed.py
      - pipeline/corrector.py
      - pipeline/transitions.py
      - models/experts/pushoff
      - models/experts/flight
      - models/experts/landing
      - models/corrector/bc
      - models/corrector/rl
      - pipeline/__init__.py
      - pipeline/banks.py
      - pipeline/config.py
      - pipeline/datasets.py
      - pipeline/env.py
      - pipeline/errors.py
      - pipeline/experts.py
      - pipeline/harvest.py
      - pipeline/io.py
      - pipeline/keys.py
      - pipeline/phases.py
      - pipeline/rewards.py
      - pipeline/robot.py
      - pipeline/sim.py
      - pipeline/state.py
      - pipeline/assets/onelegjump.xml
      - pipeline/disturbance.py
      - pipeline/eval_expert.py
    params:
      - env
      - phases
      - transitions
      - disturbance
      - corrector.teacher
      - corrector.search
      - corrector.net.max_correction
      - evaluate.max_time
      - sweep
    outs:
      - reports/sweep.json:
          cache: false

  report:
    cmd: python -m stages.report
    deps:
      - stages/report.py
      - pipeline/report.py
      - pipeline/render.py
      - pipeline/evaluate.py
      - reports/metrics.json
      - reports/sweep.json
      - reports/experts.json
      - models/experts/pushoff
      - models/experts/flight
      - models/experts/landing
      - models/corrector/bc
      - models/corrector/rl
      - pipeline/__init__.py
      - pipeline/banks.py
      - pipeline/composed.py
      - pipeline/config.py
      - pipeline/corrector.py
      - pipeline/datasets.py
      - pipeline/env.py
      - pipeline/errors.py
      - pipeline/eval_expert.py
      - pipeline/experts.py
      - pipeline/harvest.py
      - pipeline/keys.py
      - pipeline/phases.py
      - pipeline/release.py
      - pipeline/rewards.py
      - pipeline/robot.py
      - pipeline/search_teacher.py
      - pipeline/sim.py
      - pipeline/state.py
      - pipeline/transitions.py
      - pipeline/assets/onelegjump.xml
      - pipeline/disturbance.py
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
    outs:
      - reports/report.md:
          cache: false
      - reports/results.md:
          cache: false
      - reports/figures:
          cache: false
