# Learning-budget study, part 2: ARS's levers, one at a time, on
# the sweep seeds, new path 1, with the no-progress rule of part 1 on
# (study_stall.yaml; its latent_path1 runs at 1 M steps are this study's
# baseline: N 8, b 4, step 0.015, noise 0.03). Results: bench/studies/study_budget.md,
# "Learning budget".
#
# Run from the repository root:   hrl batch bench/experiments/study_budget.yaml
experiment: study_budget
description: ARS levers one at a time (step size, directions), flat baseline, antithetic expert pre-training, path 1, sweep seeds
seeds: [1, 2]
sweep_seeds: [1, 2]
select: {by: final_eval_return, last_evals: 5}
defaults:
  pmtg: {generator: per_leg}  # the TG these results used (the default before tg_simple)
  sim: {preset: v1}   # the physics its results were made with (bench/studies/turning_fidelity.md)
  max_iterations: 0
  max_env_steps: 1000000      # BUDGET: every run
  checkpoint_every: 5
  no_progress_s: 2
  no_progress_m: 0.1
  ars:
    version: V2
    num_directions: 8
    top_directions: 4
    step_size: 0.015
    noise_std: 0.03
    eval_episodes: 1
stages:
  # Twice the step size: larger updates for the same number of them.
  - name: latent_step
    method: latent
    latent_dim: 4
    path: paths/path1_v1.yaml
    ars: {step_size: 0.03}
  # Half the directions (and of the top ones): twice the updates per env step.
  - name: latent_dirs
    method: latent
    latent_dim: 4
    path: paths/path1_v1.yaml
    ars: {num_directions: 4, top_directions: 2}
  # The flat baseline at the baseline's settings.
  - name: flat_path1
    method: flat
    path: paths/path1_v1.yaml
  # The expert's low level with antithetic commands (expert.antithetic_command:
  # the command for the first half of each episode, its negation for the
  # second), at the paper's alpha (80) and budget: with one command per
  # episode, seed 2 learnt no left turn (study_stall.yaml, bench/studies/study_expert.md).
  - name: expert_pretrain
    method: expert
    task: expert_pretrain
    no_progress_s: 0          # no path: the rule does not apply
    expert: {antithetic_command: true}
  - name: expert_path1
    method: expert
    path: paths/path1_v1.yaml
    init_from: expert_pretrain
    freeze: [low_level]
  # Antithetic commands with the steering term weighted twice as much (alpha
  # 40): at alpha 80 both antithetic seeds walk fast (0.34-0.60 m/s) and drift
  # right at input 0, and seed 2 still turns right for every input.
  - name: expert_pretrain_a40
    method: expert
    task: expert_pretrain
    no_progress_s: 0
    expert: {antithetic_command: true, alpha: 40}
