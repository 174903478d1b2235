# pendulum_swingup: section 6.3 (chapter VI). A 2 kg pendulum of 0.6 m swings up from hanging to
# upright in 10 s minimising the squared torque, in a stochastic environment: 30 episodes share
# open-loop torques and one P and one D feedback gain, Gaussian noise on the angular acceleration
# with SD sigma (rad/s^2), the text's levels 0.001, 0.01, 0.05, 0.1, 0.5, 1; midpoint, 60 nodes.
# Noise continuation: sigma = 0 (deterministic, one episode) warm-starts the smallest noise, and so
# on. The feedback factor repeats the sweep with the gains fixed at zero, to show that feedback
# reduces the spread (outcome final_angle_sd_rad). With feedback, the task_constraint factor
# constrains the end state either on the episode mean (eq 6.17; averaging lets episodes hang on
# both sides of the target) or on the circular mean of the end angle with a spread bound
# (circular_spread_rad 0.05), which keeps every episode up (outcome task_success_fraction).
name: pendulum_swingup
description: section 6.3 swing-up, deterministic and stochastic, with and without feedback, mean or circular-mean end
task: pendulum_swingup
options:
  nodes: 60
  episodes: 30
  duration_s: 10.0
  scheme: midpoint
factors:
  - name: feedback
    path: feedback
    values: [shared, none]
  - name: task_constraint
    path: task_constraint
    values: [mean, circular_mean]
    within: {feedback: [shared]}
  - name: sigma
    path: sigma
    values: [0.0, 0.001, 0.01, 0.05, 0.1, 0.5, 1.0]
    chain: true
