"""A Gymnasium-style environment over one study's trials (docs/python.md).

The plant, disturbances, noise, delay, saturation and actuators are the study's, stepped by the
same trial loop the benchmark runs (studies/simulation/trial.h, TrialStepper), so a policy
trained here is evaluated on exactly the benchmark's trials: reset(seed=i) is trial i, with the
current, waves, noise and mismatch every built-in controller sees on trial i. It follows
Gymnasium's API (reset(seed) -> (observation, info); step(action) -> (observation, reward,
terminated, truncated, info)) without importing gymnasium.

Observation, at control sample k (t_k = k h): the measured state as a controller sees it, then
the reference,
    [xi_m (6 + n), zeta_m (6 + n), xi_d, xi_d_dot, xi_d_ddot]    [m, rad, m/s, rad/s, m/s^2, ...]
Action: tau = [F; W; tau_q] [N, N m] in the vehicle frame, held over [t_k, t_k+1).
Reward after step k, from the true state at t_k+1:
    r_k = -h (|e_p|^2 / sigma_p^2 + |e_a|^2 / sigma_a^2 + |e_q|^2 / sigma_q^2),   e = xi_d - xi,
e_p the position, e_a the Euler angles and e_q the joints; sigma_p = 1 cm and
sigma_a = sigma_q = 1 deg by default. The sum over an episode approximates -integral of that
cost. The last sample's action is held over no time: its reward is 0 and the episode is
truncated. A trial that fails (a sanity bound, a non-finite state, the integrator) terminates,
with failure_reward added.
"""

import math

import numpy as np

from . import _uvmsbench


class Box:
    """A Gymnasium-style description of a real vector space (gymnasium.spaces.Box's fields,
    without importing gymnasium): shape, dtype, low and high (arrays of that shape), and the
    name of every entry."""

    def __init__(self, names, low=-np.inf, high=np.inf):
        self.names = list(names)
        self.shape = (len(self.names),)
        self.dtype = np.dtype(np.float64)
        self.low = np.full(self.shape, low, dtype=self.dtype)
        self.high = np.full(self.shape, high, dtype=self.dtype)

    def contains(self, x):
        x = np.asarray(x)
        return (x.shape == self.shape and bool(np.all(np.isfinite(x)))
                and bool(np.all(x >= self.low)) and bool(np.all(x <= self.high)))

    def __repr__(self):
        return f"Box({self.shape[0]}: {', '.join(self.names)})"


class UvmsEnv:
    """Episodes of a study's trials; see the module's docstring for the spaces and reward.

    Only the study's plant, trials and disturbances are used: its `controllers` are not (the
    policy outside is the controller), so a list naming a plugin that is not loaded, or gains
    meant for another arm, does not refuse the study.

    Attributes, for an arm of n joints (num_dof = 6 + n):
      action_size       num_dof: tau = [F; W; tau_q] [N, N m], in the vehicle frame.
      observation_size  5 num_dof: [xi_m, zeta_m, xi_d, xi_d_dot, xi_d_ddot], the measured state
                        then the reference, named entry by entry in observation_names.
      action_space, observation_space
                        the same as Gymnasium-style Box descriptions (shape, dtype float64,
                        low = -inf, high = inf, names); a study's saturation, if any, acts in
                        the plant, not on the space.
      dof_names, sample_period_s [s], num_dof.
    """

    def __init__(self, study, overrides=None, base_dir=None, position_scale_m=0.01,
                 angle_scale_rad=math.radians(1.0), failure_reward=-100.0):
        self._study = study if isinstance(study, dict) else str(study)
        self._overrides = dict(overrides or {})
        self._base_dir = base_dir
        self.position_scale_m = float(position_scale_m)
        self.angle_scale_rad = float(angle_scale_rad)
        self.failure_reward = float(failure_reward)
        self._episode = _uvmsbench.Episode(self._study, 0, self._overrides, self._base_dir)
        self.num_dof = self._episode.num_dof
        self.dof_names = list(self._episode.dof_names)
        self.sample_period_s = self._episode.sample_period_s
        self.action_size = self.num_dof
        self.observation_size = 5 * self.num_dof
        self.observation_names = [f"{part}{name}" for part in
                                  ("xi_", "zeta_", "xi_d_", "xi_d_dot_", "xi_d_ddot_")
                                  for name in self.dof_names]
        self.action_space = Box([f"tau_{name}" for name in self.dof_names])
        self.observation_space = Box(self.observation_names)
        self._trial = None

    def evaluation_seeds(self):
        """The study's trials, first_trial .. first_trial + trials - 1: the seeds on which the
        benchmark's tables are computed (held out from a tuning's training trials)."""
        return range(self._episode.first_trial, self._episode.first_trial + self._episode.trials)

    def reset(self, seed=None, options=None):
        """Starts trial `seed` (default the study's first trial) at t = 0."""
        del options
        self._trial = self._episode.first_trial if seed is None else int(seed)
        self._episode = _uvmsbench.Episode(self._study, self._trial, self._overrides,
                                           self._base_dir)
        return self._observation(), self._info()

    def step(self, action):
        """Holds `action` (tau, 6 + n) for one sample period."""
        if self._trial is None:
            raise RuntimeError("UvmsEnv.step before reset")
        episode = self._episode
        if episode.finished:
            raise RuntimeError("UvmsEnv.step after the episode ended; call reset")
        last = episode.sample + 1 == episode.num_samples
        episode.apply(np.asarray(action, dtype=float))
        terminated = episode.failed
        truncated = episode.finished and not terminated
        reward = 0.0 if last else self._reward()
        if terminated:
            reward = (reward if math.isfinite(reward) else 0.0) + self.failure_reward
        info = self._info()
        if episode.finished:
            info["result"] = episode.result()
        return self._observation(), reward, terminated, truncated, info

    def trace(self):
        """The episode so far as simulate() returns a trace: numpy arrays per control sample."""
        return self._episode.trace()

    def _observation(self):
        xi, zeta = self._episode.measurement
        ref = self._episode.reference
        return np.concatenate([xi, zeta, ref.xi_d, ref.xi_d_dot, ref.xi_d_ddot])

    def _reward(self):
        xi, _ = self._episode.state
        e = self._episode.reference.xi_d - xi
        cost = (np.dot(e[:3], e[:3]) / self.position_scale_m ** 2
                + np.dot(e[3:6], e[3:6]) / self.angle_scale_rad ** 2
                + np.dot(e[6:], e[6:]) / self.angle_scale_rad ** 2)
        return -self.sample_period_s * float(cost)

    def _info(self):
        xi, zeta = self._episode.state
        return {"trial": self._trial, "sample": self._episode.sample, "t": self._episode.time,
                "true_xi": xi, "true_zeta": zeta}
