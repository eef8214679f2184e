# franka_sim's start scenes, in the experiment format of docs/interfaces.md.
# Poses in panda_link0; quaternions [w, x, y, z]. Profile frames as in the thesis' Figure 3.3.
experiments:
  # The thesis' default task: L-shape, the robot holds the horizontal profile (HumV_RobH).
  # The robot's profile lies on the table along x (z up); the person holds theirs upright, marker
  # end on top (x_h down), the face that meets the robot's profile toward the robot (z_h = -x).
  - name: default
    task: L
    t_percentage: 0
    assignment: HumV_RobH
    hand: right
    table_side: front
    robot_start: [0.0, -0.7853981633974483, 0.0, -2.356194490192345, 0.0, 1.5707963267948966, 0.7853981633974483]
    robot_profile: {position: [0.45, -0.25, 0.01], quaternion: [1.0, 0.0, 0.0, 0.0]}
    human_profile: {position: [0.60, 0.05, 0.30], quaternion: [0.0, 0.7071067811865476, 0.0, -0.7071067811865476]}
    seed: 1
  # The default task with the person holding the profile aside (human_rest) until the controller
  # reaches one of franka_sim.person.present_on_states, then presenting it at human_profile.
  - name: default_rest
    task: L
    t_percentage: 0
    assignment: HumV_RobH
    hand: right
    table_side: front
    robot_start: [0.0, -0.7853981633974483, 0.0, -2.356194490192345, 0.0, 1.5707963267948966, 0.7853981633974483]
    robot_profile: {position: [0.45, -0.25, 0.01], quaternion: [1.0, 0.0, 0.0, 0.0]}
    human_profile: {position: [0.60, 0.05, 0.30], quaternion: [0.0, 0.7071067811865476, 0.0, -0.7071067811865476]}
    human_rest: {position: [0.75, 0.35, 0.20], quaternion: [0.0, 0.7071067811865476, 0.0, -0.7071067811865476]}
    seed: 1
  # L-shape with the robot holding the vertical profile (HumH_RobV): it picks its profile off the
  # table and turns it upright; the person holds theirs horizontal, x_h along -y, z_h up.
  - name: humh_robv
    task: L
    t_percentage: 0
    assignment: HumH_RobV
    hand: right
    table_side: front
    robot_start: [0.0, -0.7853981633974483, 0.0, -2.356194490192345, 0.0, 1.5707963267948966, 0.7853981633974483]
    robot_profile: {position: [0.45, -0.25, 0.01], quaternion: [1.0, 0.0, 0.0, 0.0]}
    human_profile: {position: [0.55, 0.15, 0.22], quaternion: [0.7071067811865476, 0.0, 0.0, -0.7071067811865476]}   # x_h = -y, as v_L_front_right: the hand clear of the robot's own path (SSM), link 4 clear of the held profile
    seed: 2
