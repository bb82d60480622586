# SAC for the pincer family (host_learner/config/families/pincer_arm.yaml): the released MTRF values
# (sac_released.yaml) except where a 100-step phase of a 4-D planar task wants otherwise.
# Tried in 20k-step runs B and D (docs/experiments/README.md "The arm pincer's tuning rounds"): neither these nor the released
# values (A, C) got a grasp to hold at a phase's end yet; kept as the starting point for tuning.
preset: released_mtrf
hidden: [256, 256]
batch_size: 256
replay_capacity: 1000000
actor_lr: 3.0e-4
critic_lr: 3.0e-4
alpha_lr: 3.0e-4
gamma: 0.95                # the shaped rewards pay within a phase: a ~20-step horizon is enough
tau: 5.0e-3
utd_ratio: 1
initial_random_steps: 500  # per policy; 3 policies, so 1500 random steps before all act
