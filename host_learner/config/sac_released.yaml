# The released MTRF code's SAC values (the library defaults), spelled out.
preset: released_mtrf
hidden: [256, 256]
batch_size: 256
replay_capacity: 1000000
actor_lr: 3.0e-4
critic_lr: 3.0e-4
alpha_lr: 3.0e-4
gamma: 0.99
tau: 5.0e-3
utd_ratio: 1
initial_random_steps: 1000
