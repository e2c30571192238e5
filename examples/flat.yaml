# A first training run: the flat method (one linear policy over the PMTG) on
# the example path, right then left. Run it from the repository root:
#
#   build/hrl train examples/flat.yaml            # -> results/train/flat
#   build/hrl train examples/flat.yaml --seed 2   # -> results/train/flat_seed2
#
# Every field is documented in bench/EXPERIMENTS.md ("TrainingConfig fields");
# a field left out keeps its default. Without `name`, the run is named after
# this file (flat), and so is its folder.
method: flat                       # flat | expert | latent
path: examples/right_left.yaml     # relative to where hrl runs
# Episodes of the path file's time limit (0); a shorter one trains faster but
# sees less of the path.
episode_time_limit_s: 0
ars:
  num_directions: 8                # N: 2N episodes per iteration
  top_directions: 4                # b: the best b directions make the update
  step_size: 0.015
  noise_std: 0.03
  seed: 1                          # the run's one root seed (or --seed)
max_iterations: 10                 # the budget (or max_env_steps)
checkpoint_every: 5                # an interrupted run resumes from here
