# Every knob of the pipeline. `profile` picks the training budget block used by the stages
# (smoke: minutes, for tests and CI; full: the real results). Angles in radians unless *_deg.
seed: 1
profile: full

env:
  num_envs: 100          # batched envs (one MjModel, one MjData each)
  control_dt: 0.01       # s, 100 Hz policy; physics timestep (MJCF) is 0.002 -> 5 substeps
  nthread: 2             # MuJoCo batch threads
  fall:
    min_top_height: 0.9  # m, top of the robot below this = fall
    max_tilt_deg: 45.0   # |roll| or |pitch| above this = fall
    min_knee_height: 0.12  # m, knee (shank origin) below this = fall (knee on the ground)
  blowup:
    max_abs_qvel: 500.0  # |qvel| above this (or any NaN/inf, or a MuJoCo warning) = sim blow-up
  foot_contact_eps: 0.005  # m, lowest foot corner below this = foot on the ground

# Table 1 / Eq. 3 reward, one structure for all phases; each phase differs only by targets
# and weights. A target set to null drops that component from r_h (documented extension).
phases:
  pushoff:
    max_steps: 100          # 1.0 s
    targets:
      top_height: 2.5       # P_dh, scored on the ballistic apex h + max(vz_base,0)^2 / 2g (extension)
      body_length: 1.80     # R_dh, |top - foot| fully extended
      foot_height: 0.0      # F_dh
      joint_angles: [0.0, 0.0, 0.0, 0.0, 0.0, -0.3]
    ballistic_height: true
    end_bonus: true         # at takeoff, add (max_steps - t) * step reward (extension, see docs)
    posture_roll_pitch: 50.0  # k_rp: weight of roll^2 + pitch^2 in r_p
    velocity_z: false
    calm_joint_vel: 0.0005  # k_dq of r_w (extension)
    calm_spin: 50.0         # k_z of r_w: vertical angular momentum^2 (extension; no spinning takeoff)
    success_bonus: 0.0      # extra step rewards paid at a successful end (extension)
    heading_frame: true       # expert input: velocities in the heading frame, yaw removed (extension;
                              # false: the second jump turns ~100 deg and five jumps fall to 0.05)
    # takeoff bonus x (1 - cut clip((|L_xy| - free) / (full - free), 0, 1)) (extension). Off while
    # training from scratch (any cut spreads the apex, README); on in the fine-tune below
    end_bonus_angmom_cut: 0.0
    end_bonus_angmom_free: 0.0  # kg m^2/s
    end_bonus_angmom_full: 1.5  # kg m^2/s
    finetune:               # then PPO goes on from the trained expert with the cut on (extension)
      timesteps_smoke: 6400
      timesteps_full: 2000000
      end_bonus_angmom_cut: 0.4   # takeoff bonus x (1 - 0.4 min(|L_xy| / 1.5, 1))
      end_bonus_angmom_free: 0.0
      end_bonus_angmom_full: 1.5
      omega: {v: 2.0, h: 10.0, p: 0.5, c: 10.0, a: 0.5, w: 0.2, k: 1.0}  # apex kernel twice as narrow
    omega: {v: 2.0, h: 5.0, p: 0.5, c: 10.0, a: 0.5, w: 0.2, k: 1.0}
    weights: {v: 0.1, h: 0.5, p: 0.1, c: 0.2, a: 0.1, w: 0.2, k: 0.0}
    init:
      squat: [0.15, 0.6]    # phi of the squat q = (0, 0, phi, 0, 2 phi, phi)
      joint_offset: [0.0, 0.0, 0.0, 0.0, 0.0, 0.0]  # added to the squat pose
      joint_noise: 0.05
      base_angle_noise: 0.03
      base_lin_vel_noise: 0.05
      base_ang_vel_noise: 0.1
      joint_vel_noise: 0.1
      joint_vel_offset: [0.0, 0.0, 0.0, 0.0, 0.0, 0.0]
      vz: [0.0, 0.0]
      foot_clearance: [0.0, 0.0]
  flight:
    max_steps: 150          # 1.5 s
    targets:
      top_height: 2.5
      body_length: 1.75
      foot_height: null
      joint_angles: [0.0, 0.0, 0.25, 0.0, 0.5, 0.25]  # touch down with a bent knee
    ballistic_height: true
    end_bonus: true         # at a foot-first touchdown (extension)
    posture_roll_pitch: 30.0
    velocity_z: false
    calm_joint_vel: 0.002
    calm_spin: 0.0          # L_z is conserved in the air
    success_bonus: 0.0
    heading_frame: true
    omega: {v: 2.0, h: 3.0, p: 1.0, c: 10.0, a: 0.5, w: 0.05, k: 1.0}
    weights: {v: 0.05, h: 0.15, p: 0.35, c: 0.4, a: 0.1, w: 0.1, k: 0.0}
    init:                   # the crouch-trained push-off expert's takeoffs, plus noise
      from_expert: models/experts/pushoff_crouch
      squat: [0.0, 0.0]
      joint_offset: [0.0, 0.0, 0.0, 0.0, 0.0, 0.0]
      joint_noise: 0.03
      base_angle_noise: 0.01
      base_lin_vel_noise: 0.05
      base_ang_vel_noise: 0.03
      joint_vel_noise: 0.15   # rad/s; 0.5 gave |L| 3x the takeoff's, more than any landing survives
      joint_vel_noise_keeps_angmom: true  # internal motion: the base rate absorbs it (extension)
      joint_vel_offset: [0.0, 0.0, 0.0, 0.0, 0.0, 0.0]
      vz: [0.0, 0.0]
      foot_clearance: [0.0, 0.0]
  landing:
    max_steps: 100          # 1.0 s
    targets:
      top_height: 1.72
      body_length: 1.70
      foot_height: 0.0
      joint_angles: [0.0, 0.0, 0.25, 0.0, 0.5, 0.25]
    ballistic_height: false
    end_bonus: false
    posture_roll_pitch: 30.0
    velocity_z: true      # r_v includes vz (extension)
    calm_joint_vel: 0.002
    calm_spin: 10.0
    success_bonus: 30.0     # settled at the end of the window (extension)
    heading_frame: true       # touchdowns come turned by up to ~1 rad
    omega: {v: 2.0, h: 5.0, p: 3.0, c: 30.0, a: 0.5, w: 0.05, k: 4.0}
    weights: {v: 0.3, h: 0.15, p: 0.25, c: 0.2, a: 0.1, w: 0.1, k: 0.2}  # k: settle crouched (0: straight knee)
    settle:
      max_speed: 0.3        # m/s, |base linear velocity| at the end of the window
      max_tilt_deg: 10.0
      max_foot_lift: 0.03   # m; a hop after touchdown ends the episode unsettled (extension)
      # settled also needs the knee (q5) bent >= this (rad; the push-off's crouches: 0.3-1.2), the
      # success bonus paid in the share clip(q5 / min_knee, 0, 1) (extension, issue 20). null: any
      # knee (a fine-tune of the released landing with 0.3 did not leave its straight knee, docs)
      min_knee: null
    init:                   # the released flight expert's states at the 2 -> 3 switch, plus noise
      from_expert: models/experts/flight
      squat: [0.0, 0.0]
      joint_offset: [0.0, 0.0, 0.0, 0.0, 0.0, 0.0]
      joint_noise: 0.03
      base_angle_noise: 0.01
      base_lin_vel_noise: 0.05
      base_ang_vel_noise: 0.03
      joint_vel_noise: 0.15   # rad/s; 0.5 gave |L| 3x the takeoff's, more than any landing survives
      joint_vel_noise_keeps_angmom: true  # internal motion: the base rate absorbs it (extension)
      # true: the flight expert flies from its own noisy training starts (touchdowns wider than the
      # chain's: a robustness margin); false: from the push-off takeoffs exactly, as the chain does.
      # Trained on false the landing settled 0.57 (README); eval-expert judges it on both (chain)
      from_expert_noise: true
      joint_vel_offset: [0.0, 0.0, 0.0, 0.0, 0.0, 0.0]
      vz: [0.0, 0.0]
      foot_clearance: [0.0, 0.0]
  # success of each phase episode (used in infos and eval): upright at its end
  success:
    pushoff_max_tilt_deg: 10.0
    flight_max_tilt_deg: 5.0

bench:
  env_steps: 1500          # batched-env steps timed (x num_envs env steps)
  raw_steps: 100000        # physics steps for the single-thread reference
  dummyvec_steps: 300      # DummyVecEnv(num_envs) steps

# PPO experts (SB3). Chosen for throughput on 2 cores: 100 envs x 64 steps = 6400 samples per
# update, minibatch 1600 (4 per epoch), 5 epochs -> 20 gradient steps per update; 128x128 MLP.
train:
  ppo:
    n_steps: 64
    batch_size: 1600
    n_epochs: 5
    learning_rate: 0.0003
    gamma: 0.99
    gae_lambda: 0.95
    clip_range: 0.2
    ent_coef: 0.0
    vf_coef: 0.5
    max_grad_norm: 0.5
    net_arch: [128, 128]
    log_std_init: -1.0
    norm_obs: true
    norm_reward: true
    update_threads: 2       # torch threads in the gradient update (collection runs on 1): 1.3x updates
  checkpoint_every: 10      # updates between checkpoints (resume point)
  # keep the best policy on validation starts (issue 20; pipeline.experts.BestOnValidation): every
  # `every` updates the deterministic policy of each phase listed runs `episodes` episodes from seed
  # `seed` (flight, landing: the chain's hand-overs); the expert written is the best. [] = the last.
  select:
    phases: [flight, landing]  # issue 20: the landing curve peaks near 8M of 12M steps
    every: 20
    episodes: 100
    seed: 4000
  # race the training seeds (issue 20, deliverable 4; pipeline.experts.train._race): each phase
  # listed trains `seeds` seeds (seed, seed + stride, ...) for timesteps_<profile> steps; the one with
  # the best validation success (train.select) goes on to the budget. The landing drew a run that
  # never learned the crouch on 1 seed in 4 (docs/experiments.md 2026-12-18); it shows by 1-2M steps.
  # Not with warm_start (that run goes on from a given expert).
  race:
    phases: [landing]
    seeds: 3
    stride: 1000
    timesteps_smoke: 6400
    timesteps_full: 2000000
  warm_start: null          # or a folder with pushoff/ flight/ landing/ (models/release): go on from those
  timesteps:
    smoke: {pushoff: 12800, flight: 12800, landing: 12800}
    full: {pushoff: 3000000, flight: 4000000, landing: 12000000}

# Transition manager (paper Eq. 6, read as guards; see pipeline/task/transitions.py) and windows.
transitions:
  takeoff_foot_clearance: 0.015  # 1->2: lowest foot corner above this (m) ...
  takeoff_min_vz: 0.0            # ... while the base moves up (m/s)
  landing_prep_height: 1.9       # 2->3: descending with the top below this (m)
  settle_speed: 0.3              # 3->1: |base velocity| below this (m/s) ...
  settle_min_time: 0.8           # ... at least this long after the 2->3 switch (s) ...
  settle_max_height: 1.78        # ... with the top no higher than this (crouched, ready to push)
  settle_min_knee: null          # ... and the knee (q5) bent >= this (rad; null: any knee; extension)
  windows: {t31: 0.2, t12: 0.5, t23: 1.0}  # s after each switch (paper: 0.2, 0.5, 1.0)
  # the cycle starts with a 3 -> 1 switch (the robot starts crouched, where a landing ends), so the
  # first push-off has its t31 window like every later one: where Table 2's start errors can be met
  start_window: true

# Repeated jumping (extension; pipeline/experts/banks.py make_chain_bank, DVC stage train_pushoff): the
# push-off expert trained from crouches (models/experts/pushoff_crouch, which the flight starts from)
# goes on with its fine-tune settings, a chain_fraction of its starts being the chain's 3 -> 1
# hand-overs (the landing expert's states when the settle guard fires), the rest its crouches.
repeat:
  chain_fraction: 0.5
  bank_cycles: 1          # 3 -> 1 hand-overs of the chain's first bank_cycles jumps
  timesteps_smoke: 6400
  timesteps_full: 1500000

# Robust experts (issue 20; extension, pipeline/task/disturbance.py). Two uses of scale_max:
# - in dvc repro (today): the push-off trains from crouches with Table 2 errors x U(0, scale_max) from the
#   start, so the flight's bank holds those takeoffs and the landing's those flights' touchdowns (1.5 from
#   scratch: the landing lost its nominal skill, settles 0.71 against 0.90);
# - `jump train-robust` (the curriculum; not a DVC stage yet): PPO goes on from each nominal expert of
#   models/experts for timesteps_<profile> more steps in chain order: the push-off from those disturbed
#   crouches, the flight from its takeoffs, the landing from those touchdowns -> models/chain. 1.5: hard
#   switching under Table 2 0.365 -> 0.51, five jumps 0.95-0.96 (docs/experiments.md 2026-12-18,
#   sessions 31 and 32).
# 0: the paper's nominal chain.
robust:
  scale_max: 1.5
  timesteps_smoke: {pushoff: 6400, flight: 6400, landing: 6400}
  timesteps_full: {pushoff: 1500000, flight: 4000000, landing: 4000000}
  # a fourth leg (0: none): after the landing's, the push-off goes on this many steps with a
  # repeat.chain_fraction share of its starts this chain's own 3 -> 1 hand-overs (its robust leg kept in
  # models/chain/pushoff/robust/, the flight's takeoffs come from it). A push-off that never met a retrained
  # landing's hand-overs lost the later jumps; 1.5M steps of this leg took them back on 2 of 3 training seeds
  # (0.87-0.89 -> 0.96-0.98; the third 0.78-0.86, docs/experiments.md 2026-12-22 session 44). Behind a
  # landing trained +8M it did not (five jumps 0.44 without it, 0.28-0.47 with it on 3 seeds; session 45), so 0 here.
  # Behind `flight` below (session 50 dvc repro): five jumps 0.74 without it, 0.81 with it, 0.91 with it and
  # landing_max_speed 0.1 (docs/experiments.md)
  handover_timesteps_smoke: 0
  handover_timesteps_full: 1500000
  # how that leg is chosen (one draw in three lost the later jumps, session 44): `seeds` runs (env seeds
  # seed + 7, + stride, ...), each judged as the chain's push-off with hard switching on `episodes` starts
  # of seed `seed` (no other stage draws it): `cycles` nominal jump cycles + one Table 2 cycle, the highest
  # sum wins (pipeline.experts.train._train_handover_leg)
  handover_race: {seeds: 3, stride: 1000, episodes: 100, seed: 6000, cycles: 5}
  # whole robust chains trained, training seeds seed, seed + draw_stride, ... (1: one chain, into models/chain/<phase>;
  # more: each in models/chain/draws/seed_<s>/, not a DVC out): the one with the best handover_race figures (its
  # seed-6000 validation chains, five nominal cycles + one Table 2 cycle) is the chain. Session 60: those figures
  # ranked the draws of training seeds 0 / 1 / 2 as fresh evaluation seeds did. Each draw costs the whole leg
  # sequence again (~22 min alone, docs/experiments.md session 62). Session 62, eight draws: one draw keeps five
  # jumps >= 0.95 on fresh seeds 3 times in 8; 3 draws with draw_stop_cycles below keep such a draw for every
  # training seed 0-5 (1: the release's, one draw; ~2 draws on average, ~44 min)
  draws: 3
  draw_stride: 1
  # with draws > 1: no draw after one whose validation chains complete five nominal cycles at least this often
  # (null: all of them; draws is then the cap). Session 62, eight draws of this recipe: the three at 0.96-1.00
  # there gave five jumps 0.95-0.99 on fresh seeds, the five at 0.21-0.90 gave 0.20-0.85 (docs/experiments.md)
  draw_stop_cycles: 0.95
  # the landing leg settles only with the knee (q5) bent >= this (rad; its `settle.min_knee`, the success
  # bonus paid in the share q5 / this): its hand-over stays crouched for the next push-off while it learns
  # the disturbed touchdowns. null: the landing's own rule. 0.3 (session 46; the release's): at +4M no effect
  # three training seeds show (hard, Table 2, probe seeds: 0.557 / 0.547 / 0.537 with it, 0.507 / 0.543 / 0.550
  # without; five jumps 0.95 / 0.97 mean). Whether it keeps a longer leg crouched (+8M lost the crouch,
  # session 45): not measured
  landing_min_knee: 0.3
  # the landing leg ends its window slower than this (m/s; its `settle.max_speed`; null: the landing's own 0.3).
  # The 3 -> 1 guard hands over at the first |v| < transitions.settle_speed after settle_min_time, so what a
  # robust landing has not slowed by then the next push-off inherits (session 50: |v_xy| 0.15-0.20 m/s at the
  # hand-over behind the capture-point flight, five jumps 0.74-0.81; 0.1 here: 0.85 -> 0.90 with the hand-over
  # leg, and 0.93 -> 0.97 with settle_min_time 0.8, docs/experiments.md session 50). Through dvc repro with
  # `flight` and the hand-over leg on: hard 0.980 / Table 2 0.610 / 2x 0.210 / five jumps 0.913, rl 0.993 / 0.593 /
  # 0.180 / 0.933 (the release: 0.987 / 0.527 / 0.147 / 0.977, rl 0.980 / 0.647 / 0.213 / 0.973): not released
  landing_max_speed: 0.1
  # the flight leg placing the foot ahead, at the capture point (null: the flight's fine-tune as it is;
  # pipeline.config.schema.RobustFlightConfig: capture_point, omega_c, weight_c, posture_roll_pitch, the leg's
  # max_tilt_deg bar, log_std reset). The foot lands behind the CoM (-0.16 |v|; capture point +0.31 |v|).
  # Probe (docs/experiments.md session 49): the released flight +4M with {omega_c: 5, weight_c: 1.0,
  # posture_roll_pitch: 3, max_tilt_deg: 25, log_std: -1.5} (foot along v -0.16 -> +0.07 |v|) and the landing
  # +4M on its touchdowns: hard, Table 2 +0.065 +- 0.018 paired vs the same landing budget on the release's
  # flight (600 starts), five jumps 0.98. Through dvc repro (session 50; flight leg 4M from the nominal flight):
  # hard Table 2 0.527 -> 0.620, five jumps 0.977 -> 0.743 (the landing hands over still moving, see
  # landing_max_speed); with the hand-over leg rl Table 2 0.710, five jumps 0.81-0.83.
  # All of it + transitions.settle_min_time 0.8 (docs/probes/2026-12-24_s51_seed1.patch, session 51), full dvc
  # repro per training seed, hard / rl: seed 0 Table 2 0.497 / 0.617, five jumps 0.983 / 0.977; seed 1 0.753 /
  # 0.803, five jumps 0.933 / 0.907 (released, session 52); seed 2 0.697 / 0.700, five jumps 0.517 / 0.480
  # keep_last: the leg keeps its last policy, not its best on train.select (the nominal flight keeps that): under
  # the 25 deg bar the validation sits at 1.0 from the first updates, and training seed 0 kept step 4.9M of 8M, a
  # flight that does not place the foot yet (five jumps 0.04). Keeping the last, hard switching on fresh seeds
  # 3801-3803, training seeds 1 (the release: it kept the last already) / 0 / 2: Table 2 0.860 / 0.777 / 0.803 (0.860 /
  # 0.717 / 0.787 keeping the best), five jumps 0.990 / 0.830 / 0.827 (0.990 / 0.040 / 0.800); session 60
  flight: {omega_c: 5.0, weight_c: 1.0, posture_roll_pitch: 3.0, max_tilt_deg: 25.0, log_std: -1.5, keep_last: true}
  # the push-off's robust and hand-over legs score r_v's error as |v_base,xy|^2 + this x |v_CoM,xy|^2 (their
  # phases.pushoff.velocity_com; null: the phase's own 0). The nominal push-off keeps its reward, so the nominal
  # chain is the same (session 55 put it there too: the later jumps were lost). Probe (session 56, the release's
  # nominal chain, seed 1; hard, seeds 1801-1803 / 1901-1903 x 100): Table 2 0.768 -> 0.822 (+0.053 +- 0.019),
  # five jumps 0.947 -> 0.982, every hand-over run 0.97-1.00 five jumps on its race (release 0.57-0.92).
  # Released through dvc repro (session 56's rule, fresh seeds 2201-2303): Table 2 hard +0.038 +- 0.018, rl +0.075
  # +- 0.018 (0.848), five jumps rl 0.968 (+0.032 +- 0.012); one training draw, seeds 0 and 2 not measured
  pushoff_velocity_com: 1.0

# The paper's Table 2 initial-state disturbances: magnitudes ~ |N(mean, std)| with a random sign
# per joint / per base angle, velocity along a uniformly random horizontal direction.
disturbance:
  joint_angle_deg: [3.82, 1.758]
  base_angle_deg: [1.37, 2.291]
  velocity_mps: [0.46, 0.407]

# The eval_experts stage (reports/experts.json): each expert's bar on three disjoint start sets.
# Training uses seed, seed + 1 (fine-tune) and seed + 2 (push-off repeat leg); none of these.
eval_experts:
  episodes: 100
  seeds: [1000, 2000, 3000]

# The harvest stage: hard-switching windows of the experts -> data/transitions/{t31,t12,t23}.
harvest:
  windows_smoke: 10
  windows_full: 100       # paper: 100 windows -> 2,000 / 5,000 / 10,000 frames

# The skill-transition corrector (paper Fig. 4, Eq. 4-5, 8-9; pipeline/corrector/net.py).
corrector:
  # the windows the corrector acts in (extension): start (the cycle start's t31 window) and the window
  # after each switch, t31 t12 t23. BC learns from those windows' frames, PPO acts in them only.
  windows: [start, t12, t23]
  # the corrector acts in the first jump cycle only: from the first landing -> push-off hand-over on,
  # hard switching (extension; false: every cycle). Its corrections of the later cycles lost a jump a
  # cycle (docs/experiments.md, 2026-12-21); BC and the two-cycle PPO train with it, its meta keeps it.
  first_cycle_only: true
  teacher:                # BC label: ramp from the outgoing to the incoming expert after each switch
    ramp_steps: {t31: 3, t12: 0, t23: 0}   # steps (0: no label); see docs/experiments.md
  search:                 # the start's window: labels found by search on copies of the start
    grid: [-0.6, -0.3, 0.0, 0.3, 0.6]      # j3, j4 candidates x max_correction (24 + zero)
    starts_smoke: 20
    starts_full: 4000
    seed: 50000           # searched starts: seeds 50000, 50001, ... (one per 100 envs)
    # label by the cycle's success (then the touchdown offset), not by the offset alone: the oracle
    # completes Table 2 0.793 of probe starts, with offset labels 0.713 (docs/experiments.md).
    # success_zero: the zero correction wherever its own cycle completes; it made bc no worse than hard
    # switching on every seed set, where success labels left bc below it (sessions 58-59, docs/experiments.md)
    score: success_zero
    top_k: 5              # the cycle runs for the zero candidate and the 5 of the smallest offset
    max_steps: 300        # control steps a candidate's cycle may take (3 s; a cycle takes ~1.4 s)
  net:
    transition_encoder: [64, 64]   # on o_trans = [a_diff, s_switch] (28)
    robot_encoder: [64, 64]        # on o_robot = [a_select, s_t] (28) (+ 5 extra inputs)
    action_model: [128, 128]       # on the concatenated features -> a_trans (6)
    extra_inputs: true    # extension: + time since the switch / window length, transition one-hot
    heading_frame: true   # extension: s_switch and s_t in their heading frames (as the experts see them)
    max_correction: 0.5   # a_trans = 0.5 x clip(output, -1, 1), in units of the torque limits
    log_std_init: -1.6    # exploration of PPO fine-tuning, in output units
  bc:
    epochs_smoke: 2
    epochs_full: 20        # 60 overfits the search labels (validation loss up, Table 2 0.40 against 0.465)
    batch_size: 256
    learning_rate: 0.001
    weight_decay: 0.0
    val_fraction: 0.15
  rl:
    timesteps_smoke: 6400
    timesteps_full: 6000000   # ~18 min here at 5.7k steps/s (3M: Table 2 0.563; 6M: 0.650)
    num_envs: 100
    seed: 7919            # training starts; evaluation seeds are 0, 1, 2, ... (never this)
    disturb_scale: [0.0, 1.5]   # Table 2 x U(0, 1.5) per training start
    imitation_weight: 1.0 # R_trans = R_phase + w R_imitation
    success_bonus: 50.0   # once, when the jump cycle completes (extension)
    max_steps: 300        # 3 s (a cycle takes ~1.4 s); the evaluation allows 6 s
    end_bonus: true       # at success, the step reward for each step left to max_steps (extension)
    touchdown_bonus: 20.0 # at the first touchdown: x exp(-omega |CoM - foot|_xy^2) (extension)
    touchdown_omega: 100.0  # 1/m^2: 0.08 m off -> 0.5 (landings that far off settle half the time)
    cycles: 2             # jump cycles per episode (max_steps each); 2+: it cannot trade the next jump
    # keep BC's skill when PPO starts: critic-only updates first (actor frozen), then the learning
    # rate ramps from lr_ramp_start x over lr_ramp_updates updates (0, 0: off; extension)
    critic_warmup_updates: 0
    lr_ramp_updates: 0
    lr_ramp_start: 0.1
    # keep the best corrector on validation chains (pipeline.corrector.rl.CorrectorOnValidation): the BC
    # start, then every `every` updates, `episodes` chains of seed `seed` (no training or evaluation draws
    # it), Table 2 x disturb_scale, `cycles` cycles each; the one completing them most often is written.
    # null: the last. Without it the RL corrector fell below its BC start on the matrix (0.613 vs 0.663).
    # min_gain_se: a PPO corrector is kept only where it completes more of those chains than the BC start by
    # more than that many paired standard errors (0: any gain); PPO from a BC at its validation's level fell
    # on it, and the best of 20 noisy checkpoints was kept (docs/experiments.md, session 59)
    select: {every: 50, episodes: 300, seed: 8000, disturb_scale: 1.0, min_gain_se: 2.0}
    checkpoint_every: 10
    ppo:
      n_steps: 64
      batch_size: 800       # 8 minibatches x 10 epochs = 80 gradient steps per 6,400 samples
      n_epochs: 10
      learning_rate: 0.0001  # 3e-4 with clip 0.2 lost the BC start corrections (Table 2 0.465 -> 0.39)
      gamma: 0.99
      gae_lambda: 0.95
      clip_range: 0.1
      ent_coef: 0.0
      vf_coef: 0.5
      max_grad_norm: 0.5
      norm_reward: true
      update_threads: 2     # torch threads in the gradient update (collection runs on 1)

# The evaluation matrix (jump evaluate, DVC stage evaluate): every variant on the same starts.
# Seeds: none is a training seed (harvest/BC: seed 0; RL: corrector.rl.seed).
evaluate:
  episodes: 100
  seeds: [1, 2, 3]
  max_time: 6.0
  record_envs: 20         # trajectories kept for the report (seed 1, nominal and Table 2)
  # the windows the trained correctors (bc, rl) act in here, among those they were trained in
  # (corrector.windows); null: all of them. t23 off: the rl corrector's first-landing corrections cost
  # the later jumps (fresh seeds 1101-1203: five jumps 0.953 against 0.900 with t23, hard 0.943; Table 2
  # 0.803 against 0.805; session 53, docs/experiments.md). Training is not changed by it.
  corrector_windows: [start, t12]

# The chain set beside this one (issue 20, deliverable 6; DVC stage evaluate_ablation ->
# reports/ablation.json, shown by the report): `variants` of the experts in `controller` (its correctors
# in controller/corrector/) on the matrix's conditions, seeds and episodes (evaluate).
ablation:
  controller: models/release/nominal   # the nominal chain (models/experts, the paper's recipe) and its corrector
  variants: [hard, rl]
  # evaluate.corrector_windows for its correctors: null, all of their own (the paper's corrector acts after
  # every switch). Not judged with t23 off; on the matrix seeds that cost it (nominal 0.957 against 0.973,
  # Table 2 0.600 against 0.633, five jumps 0.017 against 0.043; session 53).
  corrector_windows: null

# The disturbance sweep beyond the paper (DVC stage sweep -> reports/sweep.json): each variant at
# Table 2 x each scale, on seed sets disjoint from the matrix's (200 episodes per point).
sweep:
  scales: [0.0, 0.5, 1.0, 2.0, 3.0]
  seeds: [4, 5]
  episodes: 100
  variants: [hard, teacher, bc, rl]

# The report (jump report, DVC stage report -> reports/report.md, reports/figures/): its plots and
# video show the trajectories the evaluation recorded (evaluate.record_envs); this is how it renders.
report:
  render:
    width: 320
    height: 240
    fps: 50               # every 2nd control step (100 Hz)
    filmstrip_times: [0.0, 0.3, 0.6, 0.9, 1.2, 1.5, 1.8]
