# State of the simulation, published at ~status_rate.
std_msgs/Header header
string scene
string mode                       # realtime | interactive | lockstep
bool paused
bool slow_motion                  # interactive: the engine is slower than the wall clock, so
                                  # simulated time runs at real_time_factor of it (tools follow
                                  # their newest poses)
float64 sim_time                  # s since the simulation started
float64 real_time_factor          # simulated s per wall s, over the last status period
float64 lag                       # realtime: s the simulation is behind ROS time (less delay);
                                  # interactive: simulated s the last tick could not do
float64 dt                        # last time step (s)
string dt_bound                   # which limit set it: fixed, max_dt, courant, viscous, rollback
uint32 substeps                   # steps taken since the last status
uint32 solver_iterations          # pressure solver iterations of the last step
float64 solver_residual
float64 max_density_error         # max |n* - n0| / n0 of the last step
uint32 solid_substeps             # elastic sub-steps in the last step (0: no elastic solids)
uint32 fluid_particles
uint32 elastic_particles          # elastic solid particles (vessel)
uint32 wall_particles
uint32 tool_particles
uint32 rollbacks                  # total steps rolled back (halved dt)
uint64 events                     # total engine events so far
float64 leaked_volume             # blood leaked through breaches so far, m^3 (m^2 in 2D); 0 without a bleeding effect
string last_warning               # the latest warning (bad pose, unknown frame, clamped tool...)
