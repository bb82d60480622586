# The soak's fault policy (scripts/soak): a soak in simulation has no person at the robot, so its
# harness plays the operator and the host resets every FAULT the fault plan injects, the person's
# codes included (simulated_operator; host_learner/config/fault_policy.yaml is the one for real
# runs). The budget is far above the plan's rate (one injected fault every 10-30 s): a run that
# spends it faults far more often than the plan explains and fails the soak.
simulated_operator: true
reset_codes: [workspace, velocity_limit, reply_timeout, deadline_miss, motor_command_timeout,
              estop, motor_fault, encoder_spike, bus_off, position_hard_limit, temperature]
budget:
  resets: 1000
  window_s: 3600
backoff:
  first_s: 1.0
  max_s: 1.0
