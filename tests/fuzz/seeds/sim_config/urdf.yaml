model: {urdf_file: src/sim/minitaur.urdf, inertia: file}
control_period_s: 0.01
