name: pre
method: expert
task: expert_pretrain
expert: {episode_steps: 167, window_steps: 20}
