name: flat_path2
method: flat
path: paths/path2.yaml
max_env_steps: 1000
