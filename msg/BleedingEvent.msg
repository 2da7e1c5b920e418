# One bleeding event: blood leaving a body through a breach. Sequence numbers have no gaps, so a
# subscriber can tell that none was lost; cumulative_volume is the total since the start.
uint8 START=0
uint8 ONGOING=1
uint8 STOP=2
std_msgs/Header header
uint64 sequence
uint8 phase
geometry_msgs/Point position      # where the blood leaves (world frame)
float64 rate                      # m^3/s (m^2/s in 2D)
float64 cumulative_volume         # m^3 (m^2 in 2D)
