preset: high_fidelity
physics: {time_step_s: 0.002, solver_iterations: 50}
sensors: {noise_rpy_rad: 0.01}
