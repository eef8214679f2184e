# Status of a Robotiq 2F-85 (real or emulated by franka_sim), as its driver reports it.
Header header
float64 width_mm          # current opening between the pads [mm]
float64 goal_width_mm     # the opening of the active go_to [mm]
float64 speed_mm_s        # the speed of the active go_to [mm/s]
float64 force_n           # the force limit of the active go_to [N]
bool activated
bool moving               # the fingers are moving toward the goal
bool object_detected      # the fingers stalled on an object before the goal (Robotiq gOBJ)
string fault              # empty when none
