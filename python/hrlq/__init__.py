"""hrlq from Python: the simulated Minitaur path task, policies and results.

The simulation, the PMTG and the task run in C++ (the compiled ``hrlq._hrlq``)
with the GIL released; this file gives them gymnasium's conventions. Build
with ``make``, then ``PYTHONPATH=build/python /usr/bin/python3``::

    import hrlq
    env = hrlq.PathEnv("paths/path1.yaml")
    obs, info = env.reset(seed=0)
    obs, reward, terminated, truncated, info = env.step(env.action_space.sample())

gymnasium is optional (Debian does not package it): when it is importable the
spaces are ``gymnasium.spaces.Box`` and ``PathEnv`` is registered as
``hrlq/Path-v0``; otherwise ``hrlq.Box`` has the same attributes.
"""

import math

import numpy as np

from . import _hrlq
from ._hrlq import Policy, episode_seed, evaluate, path_geometry, read_progress, read_table

__all__ = ["PathEnv", "HierarchicalEnv", "VectorPathEnv", "Policy", "Box", "episode_seed", "evaluate", "path_geometry", "read_progress", "read_table",
           "read_trajectory", "read_summary", "to_pandas"]

try:  # pragma: no cover - depends on the machine
    import gymnasium as _gym
except ImportError:  # Debian 12 has no gymnasium package
    _gym = None


class Box:
    """A box of float64 values, as gymnasium.spaces.Box (low, high, shape, dtype, sample, contains)."""

    def __init__(self, low, high, shape, dtype=np.float64, seed=None):
        self.shape = tuple(shape)
        self.dtype = np.dtype(dtype)
        self.low = np.full(self.shape, low, dtype=self.dtype)
        self.high = np.full(self.shape, high, dtype=self.dtype)
        self._rng = np.random.default_rng(seed)

    def seed(self, seed=None):
        self._rng = np.random.default_rng(seed)

    def sample(self):
        lo = np.where(np.isfinite(self.low), self.low, -1.0)
        hi = np.where(np.isfinite(self.high), self.high, 1.0)
        return self._rng.uniform(lo, hi).astype(self.dtype)

    def contains(self, x):
        x = np.asarray(x)
        return x.shape == self.shape and bool(np.all(x >= self.low) and np.all(x <= self.high))

    def __repr__(self):
        return f"Box({self.low.min()}, {self.high.max()}, {self.shape}, {self.dtype})"


def _reset_arguments(env, seed, options):
    """reset()'s checks, shared by the envs: the seed as an int (or None), no options."""
    if options:
        raise ValueError(f"options: {type(env).__name__} takes none, got {sorted(options)}")
    if seed is None:
        return None
    if isinstance(seed, bool) or not isinstance(seed, (int, np.integer)) or seed < 0:
        raise ValueError(f"seed: expected a non-negative integer, got {seed!r}")
    return int(seed)


def _box(low, high, shape):
    if _gym is not None:  # pragma: no cover
        return _gym.spaces.Box(low=low, high=high, shape=shape, dtype=np.float64)
    return Box(low, high, shape)


class PathEnv:
    """The path task at the low-level step (the paper's flat method).

    Action: the PMTG's 16 inputs (a low level's outputs: 8 leg residuals and
    8 trajectory-generator parameters), each clipped to [-1, 1] by the PMTG.
    Observation: the flat policy's 16 raw inputs (base x, y, cos and sin of
    yaw or, with ``observation="path"``, the path frame; the PMTG's 8 phase
    values; the 4 IMU values). Reward: metres gained along the path.
    ``terminated``: goal, fall, left the path; ``truncated``: the time limit.
    ``info``: progress, goal_reached, fell, termination, position, yaw,
    time_s, steps, along_path_m, episode_return.

    Seeding: ``reset(seed=s)`` starts a sequence of episodes whose sensor
    noise is episode e's of ``hrl eval --seed s`` (``episode_seed(s, e)``),
    so a policy acting here gives hrl eval's episodes; ``reset()`` goes on
    to the next episode of the sequence.

    Arguments: ``path`` (a path file), ``preset`` or ``sim_config`` (a YAML
    simulation config), ``time_limit_s`` (0: the path file's), ``pmtg`` (a
    ``Policy`` whose PMTG to use, or "tg_simple" (default) or "per_leg"),
    ``observation`` ("pose" or "path"), ``imu_noise_rad`` and
    ``imu_rate_noise_radps`` (the IMU's Gaussian noise, standard deviations;
    None: the preset's or config's, which for the presets is none). A bad
    argument raises ValueError naming it.
    """

    metadata = {"render_modes": []}

    def __init__(self, path, preset="default", sim_config="", time_limit_s=0.0, pmtg=None, observation="pose",
                 imu_noise_rad=None, imu_rate_noise_radps=None):
        self._episode = _hrlq.PathEpisode(str(path), preset=preset, sim_config=str(sim_config),
                                          time_limit_s=float(time_limit_s), pmtg=pmtg, observation=observation,
                                          imu_noise_rad=imu_noise_rad, imu_rate_noise_radps=imu_rate_noise_radps)
        self.observation_space = _box(-math.inf, math.inf, (_hrlq.PathEpisode.obs_dim,))
        self.action_space = _box(-1.0, 1.0, (_hrlq.PathEpisode.action_dim,))
        self.control_period_s = self._episode.control_period_s
        self._root = 0
        self._next = 0
        self._running = False

    def reset(self, seed=None, options=None):
        seed = _reset_arguments(self, seed, options)
        if seed is not None:
            self._root, self._next = seed, 0
            self.action_space.seed(seed)
        obs = self._episode.reset(episode_seed(self._root, self._next))
        self._next += 1
        self._running = True
        return obs, self._episode.info()

    def step(self, action):
        if not self._running:
            raise ValueError("step: the episode is over (or not started); call reset()")
        a = np.asarray(action, dtype=np.float64)
        obs, reward, terminated, truncated, _ = self._episode.step(a)
        if terminated or truncated:
            self._running = False
        return obs, reward, terminated, truncated, self._episode.info()

    def close(self):
        self._running = False


class HierarchicalEnv:
    """The path task at the high-level step, over a frozen low level from a policy file (latent or expert).

    Action (k + 1 values): the command (k, each clipped to [-1, 1]) and the
    duration output, mapped onto [min_duration_steps, max_duration_steps]
    low-level steps as the paper's high level's (the policy file's bounds);
    exactly what the policy's own high level makes of its outputs
    (``policy.high_level_outputs(obs)``), so that it reproduces hrl eval.
    The step runs the low level (and its PMTG) in C++ for that many steps or
    until the episode ends. Observation: the high level's 4 inputs (x, y,
    cos and sin of yaw; the path frame if the policy was trained on it).
    Reward: metres gained along the path during the step. ``info`` as
    PathEnv's, plus ``low_level_steps``. Seeding as PathEnv's.
    """

    metadata = {"render_modes": []}

    def __init__(self, path, policy, preset="default", sim_config="", time_limit_s=0.0, imu_noise_rad=None,
                 imu_rate_noise_radps=None):
        if isinstance(policy, (str, bytes)) or hasattr(policy, "__fspath__"):
            policy = Policy(str(policy))
        if not isinstance(policy, Policy):
            raise ValueError(f"policy: expected a Policy or a policy file, got {type(policy).__name__}")
        self.policy = policy
        self._episode = _hrlq.HighLevelEpisode(str(path), policy, preset=preset, sim_config=str(sim_config),
                                               time_limit_s=float(time_limit_s), imu_noise_rad=imu_noise_rad,
                                               imu_rate_noise_radps=imu_rate_noise_radps)
        self.observation_space = _box(-math.inf, math.inf, (_hrlq.HighLevelEpisode.obs_dim,))
        self.action_space = _box(-1.0, 1.0, (self._episode.action_dim,))
        self.min_duration_steps = self._episode.min_duration_steps
        self.max_duration_steps = self._episode.max_duration_steps
        self._root = 0
        self._next = 0
        self._running = False

    reset = PathEnv.reset

    def step(self, action):
        if not self._running:
            raise ValueError("step: the episode is over (or not started); call reset()")
        obs, reward, terminated, truncated, n = self._episode.step(np.asarray(action, dtype=np.float64))
        if terminated or truncated:
            self._running = False
        info = self._episode.info()
        info["low_level_steps"] = n
        return obs, reward, terminated, truncated, info

    def close(self):
        self._running = False


class VectorPathEnv:
    """``num_envs`` PathEnvs stepped together in C++ threads (``threads``), with the GIL released.

    Arrays in and out: actions (num_envs, 16), observations (num_envs, 16),
    rewards, terminated, truncated (num_envs,). Env i runs the episodes of a
    PathEnv seeded ``seed + i`` (gymnasium's convention), so every result is
    the same whatever the number of threads. An env whose episode ends is
    reset in the same step (gymnasium's autoreset before 1.0): its returned
    observation is its next episode's first; ``info["final_observation"]``
    holds the last one and ``info["_final_observation"]`` says which rows
    ended. ``info`` also carries progress, episode_return, goal_reached and
    fell of the step's episode (before a reset).
    """

    metadata = {"render_modes": [], "autoreset_mode": "same-step"}

    def __init__(self, path, num_envs, threads=1, preset="default", sim_config="", time_limit_s=0.0, pmtg=None,
                 observation="pose", imu_noise_rad=None, imu_rate_noise_radps=None):
        self._vec = _hrlq.VectorPathEpisode(str(path), int(num_envs), preset=preset, sim_config=str(sim_config),
                                            time_limit_s=float(time_limit_s), pmtg=pmtg, observation=observation,
                                            threads=int(threads), imu_noise_rad=imu_noise_rad,
                                            imu_rate_noise_radps=imu_rate_noise_radps)
        self.num_envs = self._vec.num_envs
        self.single_observation_space = _box(-math.inf, math.inf, (_hrlq.PathEpisode.obs_dim,))
        self.single_action_space = _box(-1.0, 1.0, (_hrlq.PathEpisode.action_dim,))
        self.observation_space = _box(-math.inf, math.inf, (self.num_envs, _hrlq.PathEpisode.obs_dim))
        self.action_space = _box(-1.0, 1.0, (self.num_envs, _hrlq.PathEpisode.action_dim))
        self._seed = 0

    def reset(self, seed=None, options=None):
        seed = _reset_arguments(self, seed, options)
        if seed is not None:
            self._seed = seed
        return self._vec.reset(self._seed), {}

    def step(self, actions):
        obs, reward, terminated, truncated, info = self._vec.step(np.asarray(actions, dtype=np.float64))
        info["_final_observation"] = terminated | truncated
        return obs, reward, terminated, truncated, info

    def close(self):
        pass


def read_trajectory(file):
    """A trajectory CSV (hrl eval --trajectory, a run's eval_trajectory.csv) as columns of numpy arrays."""
    return read_table(str(file))


def read_summary(folder):
    """An experiment's summary.csv (hrl batch) as columns; names as lists of str, numbers as arrays."""
    import os
    return read_table(os.path.join(str(folder), "summary.csv"),
                      text_columns=["path", "method", "stage", "setting"])


def to_pandas(columns):
    """Columns (read_progress, read_trajectory, read_summary) as a pandas DataFrame, when pandas is installed."""
    import pandas as pd  # optional
    return pd.DataFrame({k: list(v) if isinstance(v, list) else v for k, v in columns.items()})


if _gym is not None:  # pragma: no cover
    try:
        _gym.register(id="hrlq/Path-v0", entry_point="hrlq:PathEnv")
        _gym.register(id="hrlq/HierarchicalPath-v0", entry_point="hrlq:HierarchicalEnv")
    except Exception:  # already registered
        pass
