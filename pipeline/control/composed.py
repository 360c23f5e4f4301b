"""The composed controller: the three experts, the transition manager and an optional corrector,
acting in N simulations through jump cycles 1 -> 2 -> 3 -> 1 -> ...

Per control step, for every env: the selected expert pi_n acts (a_select, Eq. 7); inside a transition
window the outgoing expert acts too (a_out) and a_diff = a_out - a_select (the paper's a^1 - a^2);
a corrector, when given and only inside windows, adds a_trans; the final action is
clip(a_select + a_trans, -1, 1). Without a corrector this is hard switching. The windows a corrector
acts in are its ``windows`` (``corrector.windows``, default every one): the cycle start's t31 window
``start`` and the windows ``t31``, ``t12``, ``t23`` after each switch.

The teacher for behaviour cloning (SPEC section 5) is a short ramp from the outgoing to the incoming
expert right after each switch: label = (1 - k / R_t) a_diff at the k-th window step (k = 1, 2, ...)
for k < R_t, then 0, with R_t = ``corrector.teacher.ramp_steps[t]`` (0: no label). A cross-fade over
the whole window was measured to hurt (docs/experiments.md): across the 1.0 s t23 window it keeps
feeding the flight expert's action into the landing.

Each step is :meth:`ComposedController.observe` (the experts' actions at the current state, the
corrector's inputs) then :meth:`ComposedController.apply` (the correction, the physics, the manager);
:meth:`ComposedController.step` does both with the controller's own corrector, the RL env
(pipeline/corrector/env.py) puts PPO's action in between.
"""

from __future__ import annotations

from collections.abc import Callable, Sequence
from dataclasses import dataclass
from typing import Any

import numpy as np

from pipeline.config import CORRECTOR_WINDOWS, TRANSITION_PHASES, TRANSITIONS, Params
from pipeline.errors import JumpError
from pipeline.robot import state as S
from pipeline.sim.batch import RobotBatch
from pipeline.task.disturbance import NOMINAL, Disturbance
from pipeline.task.phases import PhaseTask
from pipeline.task.transitions import next_phase, transition_id


@dataclass
class CorrectorInput:
    """What a corrector sees of the m envs inside a transition window (the active one)."""

    a_diff: np.ndarray  # (m, 6) outgoing - incoming expert action
    s_switch: np.ndarray  # (m, 22) state at the switch
    a_select: np.ndarray  # (m, 6) selected expert's action
    state: np.ndarray  # (m, 22) current state s_t
    transition: np.ndarray  # (m,) index into TRANSITIONS
    win_step: np.ndarray  # (m,) 0-based step inside the window
    window_steps: np.ndarray  # (m,) length of that window in steps
    teacher: np.ndarray  # (m, 6) the BC label at this step
    env: np.ndarray  # (m,) env index
    start: np.ndarray  # (m,) bool: the start's t31 window (transitions.start_window), no switch


#: corrector(CorrectorInput of m envs) -> a_trans (m, 6)
Corrector = Callable[[CorrectorInput], np.ndarray]


def teacher_oracle(inp: CorrectorInput) -> np.ndarray:
    """The BC label used as the corrector itself (``jump evaluate --variant teacher``)."""
    return inp.teacher


@dataclass
class Observation:
    """:meth:`ComposedController.observe`'s result for the N envs (arrays as in :class:`StepRecord`);
    ``idx`` are the envs inside a window, ``inp`` their corrector input."""

    a_select: np.ndarray
    win_open: np.ndarray
    a_out: np.ndarray
    a_in: np.ndarray
    a_diff: np.ndarray
    teacher: np.ndarray
    active: np.ndarray
    idx: np.ndarray
    inp: CorrectorInput
    correct: np.ndarray  # (N,) bool: the active window is one the corrector acts in (idx are these)


@dataclass
class StepRecord:
    """What the controller did in one control step. Windows are per transition (index order
    :data:`TRANSITIONS`: t31, t12, t23): each runs its full length after its switch, even if the
    manager switches again inside it (the push-off lasts < 0.1 s, shorter than the 0.2 s t31 window);
    the most recently opened one is the *active* window, the one a corrector acts in."""

    state: np.ndarray  # state the actions were computed from (N, 22)
    phase: np.ndarray  # active phase (N,)
    a_select: np.ndarray  # selected expert's action (N, 6)
    a_trans: np.ndarray  # correction applied (N, 6)
    a_final: np.ndarray  # (N, 6)
    win_open: np.ndarray  # (N, 3) bool, window of each transition open at this step
    win_step: np.ndarray  # (N, 3) 0-based step inside each open window (-1 closed)
    s_switch: np.ndarray  # (N, 3, 22) state at each transition's switch
    a_out: np.ndarray  # (N, 3, 6) outgoing expert of each open window's transition
    a_in: np.ndarray  # (N, 3, 6) incoming expert of each open window's transition
    a_diff: np.ndarray  # (N, 3, 6) a_out - a_in
    teacher: np.ndarray  # (N, 3, 6) BC label (ramp of a_diff after the switch)
    active: np.ndarray  # (N,) transition index of the active window, -1 none
    reward: np.ndarray  # (N,) phase reward of the active phase
    next_state: np.ndarray  # (N, 22)
    switched: np.ndarray  # (N,) transition index of a switch at the end of this step, -1 none
    fall: np.ndarray  # (N,) bool
    blowup: np.ndarray  # (N,) bool
    top: np.ndarray  # (N, 3) top position after the step
    foot: np.ndarray  # (N, 3) foot position after the step

    @property
    def in_window(self) -> np.ndarray:
        return self.active >= 0


class ComposedController:
    """Experts + manager (+ corrector) in N simulations.

    Args:
        experts: {1: pushoff, 2: flight, 3: landing} objects with ``act(states (n, 22)) -> (n, 6)``.
        params: validated params.
        num_envs: N.
        corrector: optional callable, active only inside transition windows (the active one).
        seed: seed of the start states (env i's k-th start: default_rng([seed, i, k])).
        disturbance: the start states' disturbance (:class:`pipeline.task.disturbance.Disturbance`;
            a scale range draws the factor per start from the start's own generator).
        corrector_windows: the windows a corrector acts in (names of
            :data:`pipeline.config.CORRECTOR_WINDOWS`); default the corrector's own ``windows``
            attribute (a trained corrector's meta), else every window.
        corrector_first_cycle_only: the corrector acts in the first jump cycle only (hard switching
            from the first 3 -> 1 hand-over on); default the corrector's own ``first_cycle_only``
            attribute, else False.
    """

    def __init__(
        self,
        experts: dict[int, object],
        params: Params,
        *,
        num_envs: int,
        corrector: Corrector | None = None,
        seed: int = 0,
        disturbance: Disturbance = NOMINAL,
        corrector_windows: Sequence[str] | None = None,
        corrector_first_cycle_only: bool | None = None,
    ) -> None:
        self.disturbance = disturbance
        first = corrector_first_cycle_only
        #: the corrector acts in the first jump cycle only (before the first 3 -> 1 hand-over); default
        #: the corrector's own ``first_cycle_only`` (a trained corrector's meta), else every cycle
        self.corrector_first_cycle_only = bool(
            getattr(corrector, "first_cycle_only", False) if first is None else first
        )
        wins = corrector_windows if corrector_windows is not None else getattr(corrector, "windows", None)
        self.corrector_windows = tuple(CORRECTOR_WINDOWS if wins is None else wins)
        bad = [w for w in self.corrector_windows if w not in CORRECTOR_WINDOWS]
        if bad:
            raise JumpError(f"unknown corrector window {bad[0]!r}; expected {', '.join(CORRECTOR_WINDOWS)}")
        #: per transition index: the corrector acts in its window after a switch / in the start's
        self._acts = np.array([t in self.corrector_windows for t in TRANSITIONS])
        self._acts_start = "start" in self.corrector_windows
        ramp = params.corrector.teacher.ramp_steps
        self.ramp_steps = np.array([int(ramp[t]) for t in TRANSITIONS])
        self.experts = experts
        self.params = params
        self.n = num_envs
        self.corrector = corrector
        self.cfg = params.transitions
        self.sim = RobotBatch(
            num_envs=num_envs,
            control_dt=params.env.control_dt,
            nthread=params.env.nthread,
            max_abs_qvel=params.env.blowup.max_abs_qvel,
        )
        self.dt = params.env.control_dt
        self.window_steps = np.array([round(self.cfg.windows[t] / self.dt) for t in TRANSITIONS])
        self.tasks = {
            n: PhaseTask(name, params) for n, name in ((1, "pushoff"), (2, "flight"), (3, "landing"))
        }
        self.seed = seed
        self.reset()

    def start_states(self, ids: np.ndarray, episode: np.ndarray) -> tuple[np.ndarray, ...]:
        """Push-off start states of envs ``ids`` for their ``episode``-th start, from
        default_rng([seed, i, episode]) alone (so every variant gets the same starts for the same
        seed), with the controller's disturbance.
        Returns qpos (n, 13), qvel (n, 12), foot clearance (n,)."""
        rngs = [np.random.default_rng([self.seed, int(i), int(k)]) for i, k in zip(ids, episode, strict=True)]
        u = np.stack([r.random(PhaseTask.draws()) for r in rngs])
        qpos, qvel, clearance = self.tasks[1].sample_initial(u)
        qpos, qvel = self.disturbance.apply(rngs, qpos, qvel, self.params)
        return qpos, qvel, clearance

    def _clear(self, ids: np.ndarray) -> None:
        """A new cycle in envs ``ids`` (their state already written)."""
        self.phase[ids] = 1
        self.t_phase[ids] = 0.0
        self.win_step[ids] = -1
        self.s_switch[ids] = 0.0
        self.prev_action[ids] = 0.0
        self.alive[ids] = True
        self.landed[ids] = False
        self.settled[ids] = False
        if self.cfg.start_window:  # the start is a 3 -> 1 switch (transitions.start_window)
            self.win_step[ids, 0] = 0
            self.s_switch[ids, 0] = self.sim.state(ids)

    def start_window(self, transition: Any, idx: Any = slice(None)) -> np.ndarray:
        """Whether an open window of ``transition`` (an id, or one per env of ``idx``) is the cycle
        start's t31 window, where no expert hands over (``transitions.start_window``): the t31 window
        before the cycle's own 3 -> 1 switch. Not a transition: no data, no switch figures."""
        return (np.asarray(transition) == 0) & ~self.settled[idx]

    def cycle_done(self, rec: StepRecord) -> np.ndarray:
        """(N,) envs whose jump cycle completed with this step: the t31 window of the cycle's 3 -> 1
        switch (after its landing; not the start's window) has run its full length, no fall or blow-up."""
        last = rec.win_open[:, 0] & (rec.win_step[:, 0] + 1 == self.window_steps[0])
        return self.settled & last & ~rec.fall & ~rec.blowup

    def reset(self) -> np.ndarray:
        """Start every env at its first push-off start state."""
        n = self.n
        self.episode = np.zeros(n, np.int64)
        self.phase = np.ones(n, np.int64)
        self.t_phase = np.zeros(n)
        self.win_step = np.full((n, 3), -1, np.int64)
        self.s_switch = np.zeros((n, 3, S.STATE_DIM))
        self.prev_action = np.zeros((n, 6))
        self.alive = np.ones(n, bool)
        self.landed = np.zeros(n, bool)  # this cycle has switched 2 -> 3
        self.settled = np.zeros(n, bool)  # ... and 3 -> 1
        ids = np.arange(n)
        self.sim.set_state(ids, *self.start_states(ids, self.episode))
        self._clear(ids)
        self.state = self.sim.state()
        return self.state

    def respawn(self, ids: np.ndarray) -> None:
        """Restart envs ``ids`` (e.g. after a fall) at their next push-off start state."""
        ids = np.asarray(ids, np.int64)
        if ids.size == 0:
            return
        self.episode[ids] += 1
        self.sim.set_state(ids, *self.start_states(ids, self.episode[ids]))
        self._clear(ids)
        self.state[ids] = self.sim.state(ids)

    def _act(self, phase: np.ndarray, states: np.ndarray) -> np.ndarray:
        out = np.zeros((states.shape[0], 6))
        for n in (1, 2, 3):
            m = phase == n
            if m.any():
                out[m] = self.experts[n].act(states[m])
        return out

    def active_window(self) -> np.ndarray:
        """(N,) the most recently opened open window (the corrector's), -1 where none is open."""
        steps = np.where(self.win_step >= 0, self.win_step, np.iinfo(np.int64).max)
        act = np.argmin(steps, axis=1)
        return np.where((self.win_step >= 0).any(axis=1), act, -1)

    def corrects(self, active: np.ndarray) -> np.ndarray:
        """(N,) bool: the active window (:meth:`active_window`) is one the corrector acts in."""
        t = np.maximum(active, 0)
        start = self.start_window(t)
        ok = np.where(start, self._acts_start, self._acts[t])
        if self.corrector_first_cycle_only:  # settled: this episode has switched 3 -> 1 once
            ok = ok & ~self.settled
        return (active >= 0) & ok

    def teacher_correction(self, a_diff: np.ndarray, win_open: np.ndarray) -> np.ndarray:
        """The BC label of each open window, (N, 3, 6): (1 - k / R_t) a_diff at the k-th window step
        while k < R_t (the ramp of transition t), else 0."""
        k = np.where(win_open, self.win_step + 1, 0)
        r = self.ramp_steps[None, :]
        w = np.where(win_open & (k < r), 1.0 - k / np.maximum(r, 1), 0.0)
        return w[..., None] * a_diff

    def observe(self) -> Observation:
        """The experts' actions at the current state and the corrector's inputs (nothing moves)."""
        s = self.state
        n = self.n
        a_sel = self._act(self.phase, s)
        win_open = self.win_step >= 0
        a_out = np.zeros((n, 3, 6))
        a_in = np.zeros((n, 3, 6))
        for t, name in enumerate(TRANSITIONS):
            m = win_open[:, t]
            if m.any():
                src, dst = TRANSITION_PHASES[name]
                a_out[m, t] = self.experts[src].act(s[m])
                same = m & (self.phase == dst)
                a_in[same, t] = a_sel[same]
                other = m & ~same
                if other.any():
                    a_in[other, t] = self.experts[dst].act(s[other])
        start = win_open[:, 0] & self.start_window(0)
        a_out[start, 0] = a_in[start, 0]
        a_diff = np.where(win_open[..., None], a_out - a_in, 0.0)
        teacher = self.teacher_correction(a_diff, win_open)
        active = self.active_window()
        correct = self.corrects(active)
        idx = np.flatnonzero(correct)
        t = active[idx]
        inp = CorrectorInput(
            a_diff=a_diff[idx, t],
            s_switch=self.s_switch[idx, t],
            a_select=a_sel[idx],
            state=s[idx],
            transition=t,
            win_step=self.win_step[idx, t],
            window_steps=self.window_steps[t],
            teacher=teacher[idx, t],
            env=idx,
            start=self.start_window(t, idx),
        )
        return Observation(a_sel, win_open, a_out, a_in, a_diff, teacher, active, idx, inp, correct)

    def step(self) -> StepRecord:
        """One control step of all N envs with the controller's own corrector (if any)."""
        obs = self.observe()
        a_trans = np.zeros_like(obs.a_select)
        if self.corrector is not None and obs.idx.size:
            a_trans[obs.idx] = self.corrector(obs.inp)
        return self.apply(obs, a_trans)

    def apply(self, obs: Observation, a_trans: np.ndarray) -> StepRecord:
        """Act ``a_select + a_trans`` (N, 6; a_trans is zeroed outside the windows the corrector acts
        in), clipped, for one control step; then the manager switches phases. Dead envs are held with
        zero torque."""
        from pipeline.task.rewards import reward_terms, total_reward

        s = self.state
        n = self.n
        a_sel = obs.a_select
        a_trans = np.where(obs.correct[:, None], a_trans, 0.0)
        a_fin = np.clip(a_sel + a_trans, -1.0, 1.0)
        a_fin[~self.alive] = 0.0
        if not np.isfinite(a_fin).all():  # NaN passes np.clip; MuJoCo would only warn
            who = "an expert" if not np.isfinite(a_sel[self.alive]).all() else "the corrector"
            raise JumpError(f"{who} gave a NaN or infinite action; refusing to simulate it")

        blowup = self.sim.step(a_fin)
        s2 = self.sim.state()
        s2[blowup] = np.nan_to_num(s2[blowup], nan=0.0, posinf=0.0, neginf=0.0)
        kin = self.sim.kinematics()
        reward = np.zeros(n)
        for ph, task in self.tasks.items():
            m = self.phase == ph
            if m.any():
                terms = reward_terms(task.cfg, s2[m], kin.select(m), a_fin[m], self.prev_action[m])
                reward[m] = total_reward(task.cfg, terms)
        fall = self.tasks[1].fallen(s2, self.sim.knee_z()) & self.alive
        rec = StepRecord(
            state=s,
            phase=self.phase.copy(),
            a_select=a_sel,
            a_trans=a_trans,
            a_final=a_fin,
            win_open=obs.win_open,
            win_step=self.win_step.copy(),
            s_switch=self.s_switch.copy(),
            a_out=obs.a_out,
            a_in=obs.a_in,
            a_diff=obs.a_diff,
            teacher=obs.teacher,
            active=obs.active,
            reward=reward,
            next_state=s2,
            switched=np.full(n, -1),
            fall=fall,
            blowup=blowup & self.alive,
            top=kin.top.copy(),
            foot=kin.foot.copy(),
        )
        # windows advance and close after their length; the manager switches phases
        self.win_step = np.where(obs.win_open, self.win_step + 1, -1)
        self.win_step[self.win_step >= self.window_steps[None, :]] = -1
        self.t_phase += self.dt
        new = next_phase(self.phase, s2, self.sim.foot_min_z(), self.t_phase, self.cfg)
        new[~self.alive] = self.phase[~self.alive]
        tid = transition_id(self.phase, new)
        sw = np.flatnonzero(tid >= 0)
        self.phase = new
        self.t_phase[sw] = 0.0
        self.win_step[sw, tid[sw]] = 0
        self.s_switch[sw, tid[sw]] = s2[sw]
        self.landed |= tid == 2
        self.settled |= tid == 0
        rec.switched = tid
        self.alive &= ~(fall | blowup)
        self.prev_action = a_fin
        self.state = s2
        return rec
