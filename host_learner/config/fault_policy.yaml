# The host's fault policy (docs/safety.md "The host's fault policy"): which controller FAULTs
# `host_learner train` resets by itself, and how often, before it stops the run with a
# checkpoint and a message naming the code. Used by scripts/run-sim, the soak and the hardware
# unit alike (`train --fault-policy FILE`; `--stop-on-fault` stops on every FAULT instead).
#
# A FAULT is reset only when every latched cause is in reset_codes. Names are the fault codes of
# docs/safety.md, plus motor_command_timeout: a motor_fault whose motors reported only
# COMMAND_TIMEOUT or an output stage that is off (a command gap; the controller's hold clears
# those itself). Never reset by the host, and refused in this list: estop (a person's), and the
# causes that need one: temperature, encoder_spike, bus_off, motor_fault (a driver, encoder,
# temperature or supply fault of a motor), position_hard_limit (a joint driven past its range).
# Only a file with `simulated_operator: true` (a soak in simulation, whose harness plays the
# person) may list those; never use one on a robot.
reset_codes: [workspace, velocity_limit, reply_timeout, deadline_miss, motor_command_timeout]

# At most this many resets within any window; the next FAULT stops the run.
budget:
  resets: 30
  window_s: 3600

# Before the first reset_fault of a FAULT the host waits first_s, doubled for each reset
# already made within the last window_s (a cause that keeps coming back), up to max_s.
backoff:
  first_s: 1.0
  max_s: 60.0
