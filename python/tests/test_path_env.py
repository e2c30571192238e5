"""The Python module against its contract: gymnasium's API, hrl eval's numbers, errors as ValueError."""
import os
import subprocess

import numpy as np
import pytest

import hrlq

SRC = os.environ.get("HRLQ_SOURCE_DIR", os.path.join(os.path.dirname(__file__), "..", ".."))
HRL = os.environ.get("HRLQ_HRL", os.path.join(SRC, "build", "hrl"))
PATH1 = os.path.join(SRC, "paths", "path1.yaml")
QUICK = os.path.join(SRC, "results", "reference", "quick_v2")
FLAT = os.path.join(QUICK, "flat_path1", "N8_b4_lr0.015_nu0.03", "seed1")
LATENT = os.path.join(QUICK, "latent_path1", "N8_b4_lr0.015_nu0.03_k2", "seed1")


def test_spaces_and_one_step_follow_gymnasium():
    env = hrlq.PathEnv(PATH1, time_limit_s=0.3)
    assert env.observation_space.shape == (16,) and env.action_space.shape == (16,)
    assert env.action_space.dtype == np.float64
    assert np.all(env.action_space.low == -1.0) and np.all(env.action_space.high == 1.0)
    obs, info = env.reset(seed=1)
    assert obs.shape == (16,) and obs.dtype == np.float64
    assert env.observation_space.contains(obs)
    for key in ("progress", "goal_reached", "fell", "position", "time_s", "termination"):
        assert key in info
    out = env.step(env.action_space.sample())
    assert len(out) == 5
    obs, reward, terminated, truncated, info = out
    assert obs.shape == (16,) and isinstance(reward, float)
    assert isinstance(terminated, bool) and isinstance(truncated, bool)
    assert info["steps"] == 1
    env.close()


def test_the_time_limit_truncates_and_a_finished_episode_needs_a_reset():
    env = hrlq.PathEnv(PATH1, time_limit_s=0.12)
    env.reset(seed=0)
    steps, done = 0, False
    while not done:
        _, _, terminated, truncated, info = env.step(np.zeros(16))
        steps += 1
        done = terminated or truncated
    assert truncated and not terminated and info["termination"] == "time_limit"
    assert steps == pytest.approx(0.12 / env.control_period_s, abs=1)
    with pytest.raises(ValueError, match="reset"):
        env.step(np.zeros(16))
    obs, info = env.reset()
    assert info["steps"] == 0


def test_same_seed_same_actions_same_episode():
    def run(seed):
        env = hrlq.PathEnv(PATH1, time_limit_s=0.5)
        obs, _ = env.reset(seed=seed)
        rng = np.random.default_rng(7)
        rows = [obs]
        for _ in range(40):
            obs, *_ = env.step(rng.uniform(-1, 1, 16))
            rows.append(obs)
        return np.array(rows)
    a, b = run(3), run(3)
    assert np.array_equal(a, b)


def test_a_flat_policy_through_the_env_is_hrl_eval_bit_for_bit(tmp_path):
    """The committed quick flat policy on path 1, seed 5: hrl eval's trajectory, row for row."""
    policy = hrlq.Policy(os.path.join(FLAT, "policy.json"))
    traj = tmp_path / "eval.csv"
    subprocess.run([HRL, "eval", "--policy", policy.file, "--path", PATH1, "--seed", "5", "--trajectory", str(traj)],
                   check=True, capture_output=True)
    want = hrlq.read_trajectory(traj)
    env = hrlq.PathEnv(PATH1, pmtg=policy)
    obs, info = env.reset(seed=5)
    xs, ys, yaws, returns = [info["position"][0]], [info["position"][1]], [info["yaw"]], [0.0]
    done = False
    while not done:
        obs, reward, terminated, truncated, info = env.step(policy.flat_outputs(obs))
        xs.append(info["position"][0])
        ys.append(info["position"][1])
        yaws.append(info["yaw"])
        returns.append(info["episode_return"])
        done = terminated or truncated
    assert len(xs) == len(want["x"])
    assert np.array_equal(np.array(xs), want["x"])
    assert np.array_equal(np.array(ys), want["y"])
    assert np.array_equal(np.array(yaws), want["yaw"])
    assert np.array_equal(np.array(returns), want["return"])
    ev = hrlq.evaluate(policy, PATH1, episodes=1, seed=5)
    assert ev["mean_return"] == returns[-1]
    assert ev["per_episode"][0]["steps"] == len(xs) - 1


def test_bad_arguments_raise_value_error_naming_them():
    with pytest.raises(ValueError, match="no_such_path.yaml"):
        hrlq.PathEnv("no_such_path.yaml")
    with pytest.raises(ValueError, match="preset"):
        hrlq.PathEnv(PATH1, preset="fastest")
    with pytest.raises(ValueError, match="time_limit_s"):
        hrlq.PathEnv(PATH1, time_limit_s=-1)
    with pytest.raises(ValueError, match="observation"):
        hrlq.PathEnv(PATH1, observation="camera")
    with pytest.raises(ValueError, match="pmtg"):
        hrlq.PathEnv(PATH1, pmtg="sine")
    env = hrlq.PathEnv(PATH1)
    with pytest.raises(ValueError, match="reset"):
        env.step(np.zeros(16))
    env.reset(seed=0)
    with pytest.raises(ValueError, match="action"):
        env.step(np.zeros(15))
    with pytest.raises(ValueError, match="action"):
        env.step(np.full(16, np.nan))
    with pytest.raises(ValueError, match="seed"):
        env.reset(seed=-1)
    with pytest.raises(ValueError, match="episodes"):
        hrlq.evaluate(hrlq.Policy(os.path.join(FLAT, "policy.json")), PATH1, episodes=0)
    with pytest.raises(ValueError, match="nope.json"):
        hrlq.Policy("nope.json")


def test_a_policy_of_another_method_is_refused_by_the_flat_step():
    latent = hrlq.Policy(os.path.join(LATENT, "policy.json"))
    assert latent.method == "latent" and latent.command_dim == 2
    env = hrlq.PathEnv(PATH1, pmtg=latent)
    obs, _ = env.reset(seed=0)
    with pytest.raises(ValueError, match="method"):
        latent.flat_outputs(obs)


def test_run_folders_and_tables_read_into_numpy():
    p = hrlq.read_progress(FLAT)
    assert p["iteration"][0] == 1 and len(p["iteration"]) == len(p["env_steps"]) > 1
    assert np.all(np.diff(p["env_steps"]) >= 0)
    s = hrlq.read_summary(QUICK)
    assert "flat" in s["method"] and len(s["method"]) == len(s["n_seeds"])
    with pytest.raises(ValueError, match="progress.csv"):
        hrlq.read_progress(SRC)


def test_path_geometry_and_the_rollout_example(tmp_path):
    g = hrlq.path_geometry(PATH1)
    assert g["centreline"].shape[1] == 2 and g["left"].shape == g["right"].shape
    assert g["length_m"] > 0 and g["width_m"] > 0
    out = tmp_path / "rollout.png"
    env = dict(os.environ)
    r = subprocess.run(["/usr/bin/python3", os.path.join(SRC, "python", "examples", "rollout_plot.py"), "--out", str(out)],
                       capture_output=True, text=True, env=env)
    assert r.returncode == 0, r.stderr
    assert out.stat().st_size > 10000
    assert "progress" in r.stdout


def test_a_latent_high_level_through_the_hierarchical_env_is_hrl_eval_bit_for_bit(tmp_path):
    """The committed quick latent policy (k = 2) on path 1: its own high level acting through
    HierarchicalEnv makes hrl eval's decisions and ends where hrl eval's episode ends."""
    policy = hrlq.Policy(os.path.join(LATENT, "policy.json"))
    traj = tmp_path / "eval.csv"
    subprocess.run([HRL, "eval", "--policy", policy.file, "--path", PATH1, "--seed", "2", "--trajectory", str(traj)],
                   check=True, capture_output=True)
    want = hrlq.read_trajectory(traj)
    decided = want["decided"] == 1
    want_cmd = np.stack([want["cmd_0"][decided], want["cmd_1"][decided]], axis=1)
    want_dur = want["duration_steps"][decided]
    env = hrlq.HierarchicalEnv(PATH1, policy)
    assert env.action_space.shape == (3,) and env.observation_space.shape == (4,)
    obs, _ = env.reset(seed=2)
    cmds, durs, done, steps = [], [], False, 0
    while not done:
        y = policy.high_level_outputs(obs)
        cmds.append(np.clip(y[:2], -1, 1))
        obs, reward, terminated, truncated, info = env.step(y)
        durs.append(info["low_level_steps"])
        steps += info["low_level_steps"]
        done = terminated or truncated
    assert np.array_equal(np.array(cmds), want_cmd)
    assert np.array_equal(np.array(durs[:-1]), want_dur[:-1])  # the last one is cut by the episode's end
    assert steps == len(want["x"]) - 1
    assert info["position"][0] == want["x"][-1] and info["position"][1] == want["y"][-1]
    assert info["episode_return"] == want["return"][-1]
    with pytest.raises(ValueError, match="action"):
        env.reset(seed=0)
        env.step(np.zeros(2))
    with pytest.raises(ValueError, match="method"):
        hrlq.HierarchicalEnv(PATH1, hrlq.Policy(os.path.join(FLAT, "policy.json")))


def test_the_vector_env_is_its_envs_whatever_the_threads():
    """4 envs on 1 and 2 threads, and 4 single PathEnvs seeded 10..13: the same numbers, autoreset included."""
    rng = np.random.default_rng(0)
    actions = rng.uniform(-1, 1, (60, 4, 16))

    def vector(threads):
        env = hrlq.VectorPathEnv(PATH1, 4, threads=threads, time_limit_s=0.1)
        obs, _ = env.reset(seed=10)
        steps = [(obs, None, None, None)]
        for a in actions:
            obs, reward, terminated, truncated, info = env.step(a)
            steps.append((obs, info["final_observation"], reward, info["_final_observation"]))
        return steps

    one, two = vector(1), vector(2)
    for x, y in zip(one, two):
        for u, v in zip(x, y):
            assert (u is None and v is None) or np.array_equal(u, v)
    ends = np.array([s[3] for s in one[1:]])
    assert ends.any(), "the 0.1 s limit ends episodes within 60 steps: autoreset is exercised"
    # Env i is a PathEnv seeded 10 + i, its next episode started when one ends.
    for i in range(4):
        env = hrlq.PathEnv(PATH1, time_limit_s=0.1)
        obs, _ = env.reset(seed=10 + i)
        assert np.array_equal(obs, one[0][0][i])
        for t, a in enumerate(actions[:, i]):
            obs, reward, terminated, truncated, _ = env.step(a)
            vobs, vfinal, vreward, vend = one[t + 1]
            assert np.array_equal(obs, vfinal[i]) and reward == vreward[i]
            assert vend[i] == (terminated or truncated)
            if terminated or truncated:
                obs, _ = env.reset()
            assert np.array_equal(obs, vobs[i])
    venv = hrlq.VectorPathEnv(PATH1, 2)
    venv.reset(seed=0)
    with pytest.raises(ValueError, match="actions"):
        venv.step(np.zeros((3, 16)))
    with pytest.raises(ValueError, match="num_envs"):
        hrlq.VectorPathEnv(PATH1, 0)


def test_the_numpy_ars_example_runs_beside_hrl_train(tmp_path):
    r = subprocess.run(["/usr/bin/python3", os.path.join(SRC, "python", "examples", "ars_path.py"), "--iterations", "2",
                        "--directions", "2", "--top", "1", "--episode-s", "0.5", "--out", str(tmp_path), "--hrl", HRL],
                       capture_output=True, text=True)
    assert r.returncode == 0, r.stderr
    assert "numpy ARS iter 2" in r.stdout and "hrl train, same settings" in r.stdout
    assert hrlq.read_progress(tmp_path / "hrl_run")["iteration"][-1] == 2


def test_imu_noise_is_seeded_and_named_when_wrong():
    def first_steps(seed, noise):
        env = hrlq.PathEnv(PATH1, time_limit_s=0.2, imu_noise_rad=noise, imu_rate_noise_radps=noise)
        obs, _ = env.reset(seed=seed)
        rows = [obs]
        for _ in range(10):
            obs, *_ = env.step(np.zeros(16))
            rows.append(obs)
        return np.array(rows)
    quiet = first_steps(1, None)
    assert np.array_equal(first_steps(2, None), quiet), "the default preset has no sensor noise: seeds do not matter"
    a, b, c = first_steps(1, 0.01), first_steps(1, 0.01), first_steps(2, 0.01)
    assert np.array_equal(a, b) and not np.array_equal(a, c) and not np.array_equal(a, quiet)
    with pytest.raises(ValueError, match="imu_noise_rad"):
        hrlq.PathEnv(PATH1, imu_noise_rad=-0.1)
    with pytest.raises(ValueError, match="imu_rate_noise_radps"):
        hrlq.PathEnv(PATH1, imu_rate_noise_radps=float("nan"))


def test_evaluate_takes_the_envs_imu_noise():
    """evaluate(imu_noise_rad=...) runs the episodes a noisy PathEnv runs: the same return, seed for seed."""
    policy = hrlq.Policy(os.path.join(FLAT, "policy.json"))

    def env_return(seed, rad, rate):
        env = hrlq.PathEnv(PATH1, pmtg=policy, time_limit_s=1.0, imu_noise_rad=rad, imu_rate_noise_radps=rate)
        obs, info = env.reset(seed=seed)
        done = False
        while not done:
            obs, _, terminated, truncated, info = env.step(policy.flat_outputs(obs))
            done = terminated or truncated
        return info["episode_return"]

    noisy = hrlq.evaluate(policy, PATH1, episodes=1, seed=3, time_limit_s=1.0, imu_noise_rad=0.02,
                          imu_rate_noise_radps=0.2)
    quiet = hrlq.evaluate(policy, PATH1, episodes=1, seed=3, time_limit_s=1.0)
    assert noisy["mean_return"] == env_return(3, 0.02, 0.2)
    assert noisy["mean_return"] != quiet["mean_return"]
    with pytest.raises(ValueError, match="imu_noise_rad"):
        hrlq.evaluate(policy, PATH1, imu_noise_rad=2.0)
