name: tiny
method: latent
latent_dim: 2
path: paths/path1.yaml
episode_time_limit_s: 0.05
ars: {num_directions: 1, top_directions: 1, eval_episodes: 1}
max_iterations: 1
checkpoint_every: 1
sim: {preset: high_fidelity}
