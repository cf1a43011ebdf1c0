"""The Gymnasium-style environment: a policy stepped through it sees the benchmark's trial
(the same metrics as the trial loop), and the spaces and episode ends are as documented."""

import math

import numpy as np
import pytest

import uvmsbench

from conftest import STUDIES, PythonPd, short_study


def test_a_policy_through_the_env_reproduces_the_trial_loop():
    study = short_study(duration_s=2.0, trials=2, controllers=["py_pd"],
                        realism={"measurement_noise": {"enabled": True}})
    env = uvmsbench.UvmsEnv(study, base_dir=str(STUDIES))
    assert list(env.evaluation_seeds()) == [0, 1]
    assert env.observation_size == 40 and env.action_size == 8
    expected = uvmsbench.simulate(study, "py_pd", trial=1, base_dir=str(STUDIES))

    defaults = {p["name"]: p["default"] for p in next(
        c for c in uvmsbench.list_controllers() if c["name"] == "py_pd")["params"]}
    policy = PythonPd({k: np.broadcast_to(v, (8,)) for k, v in defaults.items()},
                      uvmsbench.Model(str(STUDIES / "../plant/models/paper_uvms.json")))
    observation, info = env.reset(seed=1)
    assert info["trial"] == 1 and info["t"] == 0.0 and observation.shape == (40,)
    steps, total, done = 0, 0.0, False
    while not done:
        xi, zeta = observation[:8], observation[8:16]
        ref = env._episode.reference  # the policy reads the reference it is given
        tau = policy.step(info["t"], xi, zeta, ref)
        observation, reward, terminated, truncated, info = env.step(tau)
        assert math.isfinite(reward) and reward <= 0.0
        total += reward
        steps += 1
        done = terminated or truncated
    assert not terminated and truncated and steps == 201  # samples 0 .. 2 s
    assert total < 0.0
    result = info["result"]
    assert result["status"] == "ok"
    assert result["metrics"] == expected["metrics"]
    np.testing.assert_array_equal(env.trace()["tau"], expected["trace"]["tau"])
    with pytest.raises(RuntimeError, match="reset"):
        env.step(np.zeros(8))


def test_observation_carries_the_reference_and_reward_the_stated_cost():
    study = short_study(duration_s=2.0, controllers=["pid"])
    env = uvmsbench.UvmsEnv(study, base_dir=str(STUDIES), position_scale_m=0.5,
                            angle_scale_rad=0.25)
    observation, _ = env.reset(seed=0)
    ref = env._episode.reference
    np.testing.assert_array_equal(observation[16:24], ref.xi_d)
    observation, reward, _, _, info = env.step(np.zeros(8))
    e = observation[16:24] - info["true_xi"]
    cost = e[:3] @ e[:3] / 0.5 ** 2 + e[3:] @ e[3:] / 0.25 ** 2
    assert reward == pytest.approx(-0.01 * cost, rel=1e-12)


def test_a_diverging_policy_terminates_with_the_failure_reward():
    study = short_study(duration_s=5.0, controllers=["pid"],
                        sanity={"max_position_error_m": 3.0})
    env = uvmsbench.UvmsEnv(study, base_dir=str(STUDIES), failure_reward=-50.0)
    env.reset(seed=0)
    push = np.array([5000.0, 0, 0, 0, 0, 0, 0, 0])
    for _ in range(500):
        _, reward, terminated, truncated, info = env.step(push)
        if terminated or truncated:
            break
    assert terminated and not truncated
    assert reward <= -50.0
    assert info["result"]["status"] == "failed"
    assert "sanity bound" in info["result"]["failure_reason"]


def test_the_env_takes_a_study_whatever_its_controllers_and_describes_its_spaces():
    """The environment never builds the study's controllers: a law of a plugin not loaded, or
    gains another arm would need, do not refuse it; its spaces are described as Gymnasium's."""
    study = short_study(duration_s=2.0, controllers=[{"name": "from_a_plugin_not_loaded"},
                                                     {"name": "pid", "params": {"kp": [1, 2]}}])
    with pytest.raises(uvmsbench.InputError):
        uvmsbench.simulate(study, base_dir=str(STUDIES))
    env = uvmsbench.UvmsEnv(study, base_dir=str(STUDIES))
    observation, _ = env.reset(seed=0)
    assert env.action_space.shape == (env.action_size,) == (8,)
    assert env.observation_space.shape == (env.observation_size,) == observation.shape == (40,)
    assert env.observation_space.names == env.observation_names
    assert env.action_space.names[0] == "tau_" + env.dof_names[0]
    assert env.observation_space.contains(observation)
    assert not env.action_space.contains(np.zeros(3))
    _, reward, terminated, _, _ = env.step(np.zeros(8))
    assert math.isfinite(reward) and not terminated
    assert "observation_size" in uvmsbench.UvmsEnv.__doc__
    assert "action_size" in uvmsbench.UvmsEnv.__doc__
