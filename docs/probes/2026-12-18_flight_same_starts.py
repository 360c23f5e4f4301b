"""Do two flight experts fail on the same starts? (/tmp/oldflight: session 27's flight, copied out of the DVC cache by its dvc.lock md5) Per-episode success and max tilt, seeds 1000/2000/3000."""
import numpy as np
from pipeline.config import load_params
from pipeline.envs.bank import load_bank
from pipeline.envs.phase_env import BatchedJumpEnv
from pipeline.experts.policy import load_expert
from pipeline.robot import state as S
p = load_params("params.yaml")
def run(d, seed, bankdir):
    ex = load_expert(d); bank = load_bank(bankdir).states
    env = BatchedJumpEnv("flight", num_envs=100, params=p, seed=seed, start_bank=bank)
    obs = env.reset(); kin = env.core.sim.kinematics(); L = np.linalg.norm(kin.angmom[:, :2], axis=1)
    act = np.ones(100, bool); succ = np.zeros(100, bool); tilt = np.zeros(100)
    while act.any():
        obs, r, done, infos = env.step(ex.act(obs))
        t = np.rad2deg(np.maximum(np.abs(obs[:, S.ROLL]), np.abs(obs[:, S.PITCH])))
        tilt[act & ~done] = np.maximum(tilt[act & ~done], t[act & ~done])
        for i in np.flatnonzero(act & done):
            succ[i] = infos[i]["is_success"]; term = infos[i]["terminal_observation"]
            tilt[i] = max(tilt[i], np.rad2deg(max(abs(term[S.ROLL]), abs(term[S.PITCH]))))
        act &= ~done
    return succ, tilt, L
for seed in (1000, 2000, 3000):
    # each flight on its own bank (the same push-off, so the same takeoffs if the banks match)
    a = run("/tmp/oldflight", seed, "/tmp/oldflight"); b = run("models/experts/flight", seed, "models/experts/flight")
    fa, fb = ~a[0], ~b[0]
    print(seed, "old fails", fa.sum(), "new fails", fb.sum(), "both", (fa & fb).sum(),
          "fail start |L| mean", a[2][fa].mean().round(2) if fa.any() else None, "all", a[2].mean().round(2),
          "fail max tilt old", np.round(a[1][fa], 1), "new", np.round(b[1][fb], 1))
b0 = load_bank("/tmp/oldflight").states; b1 = load_bank("models/experts/flight").states
print("banks", b0.shape, b1.shape, "max diff", np.abs(b0 - b1).max() if b0.shape == b1.shape else "shape differs")
