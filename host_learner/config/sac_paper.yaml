# The MTRF paper's SAC hyperparameter table (512x512, batch 1024, replay 5e5); every other value is
# the released code's default. Keys: host_learner/include/mtrf/sac/sac_config.hpp.
preset: paper
