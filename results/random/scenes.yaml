# 100 randomized scenes of SEED=1 (issue #15 item 3), written by
# hri_assembly_task.evaluation.random_scenes from config/random_scenes.yaml: do not edit;
# `make experiments SET=random N=100 SEED=1` writes it again, the same.
experiments:
  - name: rnd_s1_000        # start posture F moved, drawn 1 time to be reachable
    group: random
    task: T
    t_percentage: 14
    assignment: HumV_RobH
    hand: left
    table_side: front
    robot_start: [-0.2603, -0.2876, -0.2153, -1.8845, 0.0318, 1.7599, 0.3555]
    robot_profile: {position: [0.4703, -0.2469, 0.01], quaternion: [0.996029, 0.0, 0.0, -0.089034]}
    human_profile: {position: [0.6431, 0.0343, 0.3672], quaternion: [0.105171, -0.666318, 0.074744, 0.73442]}
    seed: 1078591221
  - name: rnd_s1_001        # start posture D moved, drawn 1 time to be reachable
    group: random
    task: L
    t_percentage: 0
    assignment: HumH_RobV
    hand: right
    table_side: side
    robot_start: [-0.0687, -0.2392, -0.0962, -1.6847, -0.0125, 1.4906, 0.8479]
    robot_profile: {position: [0.4828, 0.1569, 0.01], quaternion: [0.988561, 0.0, 0.0, -0.150823]}
    human_profile: {position: [0.5335, -0.3877, 0.2003], quaternion: [0.097085, 0.004083, 0.11287, -0.988847]}
    seed: 1090132835
  - name: rnd_s1_002        # start posture A moved, drawn 1 time to be reachable
    group: random
    task: L
    t_percentage: 0
    assignment: HumH_RobV
    hand: left
    table_side: side
    robot_start: [-0.0446, -0.721, -0.0901, -2.4376, 0.075, 1.603, 0.7266]
    robot_profile: {position: [0.5016, 0.189, 0.01], quaternion: [0.97949, 0.0, 0.0, 0.201493]}
    human_profile: {position: [0.3866, -0.4552, 0.21], quaternion: [0.99257, 0.063779, 0.100076, -0.026863]}
    seed: 901941262
  - name: rnd_s1_003        # start posture A moved, drawn 1 time to be reachable
    group: random
    task: L
    t_percentage: 0
    assignment: HumV_RobH
    hand: left
    table_side: front
    robot_start: [-0.0088, -0.703, 0.0674, -2.437, 0.0005, 1.5901, 0.8052]
    robot_profile: {position: [0.4276, -0.2265, 0.01], quaternion: [0.992879, 0.0, 0.0, 0.119127]}
    human_profile: {position: [0.6115, 0.0474, 0.3739], quaternion: [0.088188, 0.676131, 0.08147, -0.726933]}
    seed: 3890227
  - name: rnd_s1_004        # start posture D moved, drawn 1 time to be reachable
    group: random
    task: L
    t_percentage: 0
    assignment: HumH_RobV
    hand: right
    table_side: angle
    robot_start: [0.0041, -0.2328, 0.0984, -1.6732, 0.0011, 1.3, 0.7275]
    robot_profile: {position: [0.4329, 0.2091, 0.01], quaternion: [0.992664, 0.0, 0.0, 0.120906]}
    human_profile: {position: [0.5614, -0.181, 0.2269], quaternion: [0.369561, -0.043411, -0.099343, -0.92286]}
    seed: 1980752581
  - name: rnd_s1_005        # start posture F moved, drawn 2 times to be reachable
    group: random
    task: T
    t_percentage: 10
    assignment: HumH_RobV
    hand: right
    table_side: front
    robot_start: [-0.3727, -0.2764, -0.2209, -1.9146, 0.1251, 1.7994, 0.4117]
    robot_profile: {position: [0.4719, -0.1164, 0.01], quaternion: [0.99887, 0.0, 0.0, -0.047525]}
    human_profile: {position: [0.583, 0.1698, 0.2547], quaternion: [0.74562, 0.009559, 0.003379, -0.666294]}
    seed: 374664260
  - name: rnd_s1_006        # start posture E moved, drawn 1 time to be reachable
    group: random
    task: L
    t_percentage: 0
    assignment: HumH_RobV
    hand: left
    table_side: angle
    robot_start: [0.4282, -0.804, 0.155, -2.5993, 0.0997, 1.7704, 1.1033]
    robot_profile: {position: [0.4053, -0.235, 0.01], quaternion: [0.980445, 0.0, 0.0, -0.196794]}
    human_profile: {position: [0.5123, 0.122, 0.246], quaternion: [0.934965, 0.010798, -0.067654, 0.348062]}
    seed: 1732611185
  - name: rnd_s1_007        # start posture D moved, drawn 1 time to be reachable
    group: random
    task: L
    t_percentage: 0
    assignment: HumH_RobV
    hand: left
    table_side: side
    robot_start: [-0.0313, -0.2257, -0.0471, -1.6263, -0.0645, 1.4625, 0.7304]
    robot_profile: {position: [0.5177, 0.1753, 0.01], quaternion: [0.999999, 0.0, 0.0, -0.001074]}
    human_profile: {position: [0.4343, -0.4379, 0.2048], quaternion: [0.994846, 0.086582, 0.051323, 0.012303]}
    seed: 1384657225
  - name: rnd_s1_008        # start posture F moved, drawn 1 time to be reachable
    group: random
    task: T
    t_percentage: 68
    assignment: HumV_RobH
    hand: left
    table_side: front
    robot_start: [-0.3756, -0.207, -0.1443, -1.8651, 0.1242, 1.7965, 0.3679]
    robot_profile: {position: [0.454, -0.2114, 0.01], quaternion: [0.985575, 0.0, 0.0, -0.169236]}
    human_profile: {position: [0.6106, 0.0678, 0.3612], quaternion: [0.059028, 0.751117, -0.027056, -0.656968]}
    seed: 444068170
  - name: rnd_s1_009        # start posture D moved, drawn 1 time to be reachable
    group: random
    task: T
    t_percentage: 37
    assignment: HumV_RobH
    hand: left
    table_side: front
    robot_start: [-0.0141, -0.3723, 0.0927, -1.5222, 0.0574, 1.3171, 0.7438]
    robot_profile: {position: [0.4113, -0.2349, 0.01], quaternion: [0.999905, 0.0, 0.0, -0.013776]}
    human_profile: {position: [0.6462, 0.0826, 0.3695], quaternion: [0.077593, -0.712057, 0.110163, 0.689071]}
    seed: 1660503544
  - name: rnd_s1_010        # start posture B moved, drawn 1 time to be reachable
    group: random
    task: T
    t_percentage: 34
    assignment: HumV_RobH
    hand: right
    table_side: front
    robot_start: [-0.7276, -0.4997, 0.0594, -2.1292, 0.0636, 1.662, 0.2848]
    robot_profile: {position: [0.4696, -0.2443, 0.01], quaternion: [0.996373, 0.0, 0.0, 0.08509]}
    human_profile: {position: [0.6446, 0.0602, 0.3722], quaternion: [0.112254, -0.743888, 0.034412, 0.65791]}
    seed: 1582772209
  - name: rnd_s1_011        # start posture B moved, drawn 1 time to be reachable
    group: random
    task: L
    t_percentage: 0
    assignment: HumH_RobV
    hand: left
    table_side: side
    robot_start: [-0.6712, -0.4755, 0.0633, -2.1749, 0.0049, 1.7813, 0.1817]
    robot_profile: {position: [0.5321, 0.1695, 0.01], quaternion: [0.995195, 0.0, 0.0, -0.097908]}
    human_profile: {position: [0.3647, -0.4569, 0.2307], quaternion: [0.986739, -0.008196, 0.053749, -0.152937]}
    seed: 1529110189
  - name: rnd_s1_012        # start posture D moved, drawn 1 time to be reachable
    group: random
    task: T
    t_percentage: 4
    assignment: HumH_RobV
    hand: left
    table_side: side
    robot_start: [0.0204, -0.3429, 0.0179, -1.6056, 0.0801, 1.306, 0.7078]
    robot_profile: {position: [0.4639, 0.1136, 0.01], quaternion: [0.979725, 0.0, 0.0, 0.200347]}
    human_profile: {position: [0.4203, -0.3947, 0.215], quaternion: [0.988784, 0.00815, -0.018927, 0.147927]}
    seed: 460676858
  - name: rnd_s1_013        # start posture F moved, drawn 1 time to be reachable
    group: random
    task: T
    t_percentage: 11
    assignment: HumV_RobH
    hand: right
    table_side: front
    robot_start: [-0.4418, -0.2923, -0.1597, -2.05, 0.0148, 1.6628, 0.3579]
    robot_profile: {position: [0.4478, -0.2454, 0.01], quaternion: [0.987993, 0.0, 0.0, 0.154499]}
    human_profile: {position: [0.6328, 0.0487, 0.3632], quaternion: [0.083826, 0.701676, 0.125171, -0.696389]}
    seed: 2105988281
  - name: rnd_s1_014        # start posture D moved, drawn 1 time to be reachable
    group: random
    task: T
    t_percentage: 51
    assignment: HumH_RobV
    hand: left
    table_side: angle
    robot_start: [0.0272, -0.3163, 0.0442, -1.6466, -0.0788, 1.4733, 0.8807]
    robot_profile: {position: [0.4384, -0.2809, 0.01], quaternion: [0.999051, 0.0, 0.0, -0.043559]}
    human_profile: {position: [0.5592, 0.1789, 0.205], quaternion: [0.868263, 0.043079, -0.048184, 0.491877]}
    seed: 1746448699
  - name: rnd_s1_015        # start posture D moved, drawn 1 time to be reachable
    group: random
    task: T
    t_percentage: 72
    assignment: HumV_RobH
    hand: right
    table_side: front
    robot_start: [0.0952, -0.2413, 0.0454, -1.5676, 0.0051, 1.4946, 0.7966]
    robot_profile: {position: [0.42, -0.2321, 0.01], quaternion: [0.983932, 0.0, 0.0, 0.178546]}
    human_profile: {position: [0.5862, 0.05, 0.3888], quaternion: [0.085115, -0.75646, 0.117583, 0.637728]}
    seed: 1057610730
  - name: rnd_s1_016        # start posture F moved, drawn 1 time to be reachable
    group: random
    task: L
    t_percentage: 0
    assignment: HumH_RobV
    hand: left
    table_side: side
    robot_start: [-0.445, -0.2645, -0.2424, -1.8717, -0.0356, 1.738, 0.4887]
    robot_profile: {position: [0.5353, 0.1559, 0.01], quaternion: [0.988049, 0.0, 0.0, 0.154138]}
    human_profile: {position: [0.4149, -0.4448, 0.2207], quaternion: [0.979595, -0.119333, -0.051341, -0.15335]}
    seed: 884026573
  - name: rnd_s1_017        # start posture B moved, drawn 1 time to be reachable
    group: random
    task: T
    t_percentage: 70
    assignment: HumH_RobV
    hand: left
    table_side: front
    robot_start: [-0.7952, -0.4731, 0.1645, -2.1475, 0.1113, 1.8408, 0.1724]
    robot_profile: {position: [0.4619, 0.2448, 0.01], quaternion: [0.976362, 0.0, 0.0, -0.216143]}
    human_profile: {position: [0.5396, -0.1224, 0.209], quaternion: [0.650482, -0.088712, -0.020043, 0.754057]}
    seed: 101033440
  - name: rnd_s1_018        # start posture D moved, drawn 1 time to be reachable
    group: random
    task: L
    t_percentage: 0
    assignment: HumV_RobH
    hand: right
    table_side: front
    robot_start: [-0.042, -0.2693, 0.0361, -1.6045, 0.0734, 1.3198, 0.8232]
    robot_profile: {position: [0.4594, -0.225, 0.01], quaternion: [0.969379, 0.0, 0.0, 0.245571]}
    human_profile: {position: [0.6227, 0.0515, 0.3493], quaternion: [0.008499, 0.675892, -0.038634, -0.735939]}
    seed: 1934637007
  - name: rnd_s1_019        # start posture F moved, drawn 1 time to be reachable
    group: random
    task: L
    t_percentage: 0
    assignment: HumV_RobH
    hand: right
    table_side: front
    robot_start: [-0.3029, -0.3476, -0.1919, -1.9623, -0.0136, 1.826, 0.4623]
    robot_profile: {position: [0.453, -0.2699, 0.01], quaternion: [0.984591, 0.0, 0.0, 0.174872]}
    human_profile: {position: [0.6147, 0.0865, 0.3634], quaternion: [0.063299, 0.761396, -0.052161, -0.643078]}
    seed: 782558977
  - name: rnd_s1_020        # start posture B moved, drawn 1 time to be reachable
    group: random
    task: T
    t_percentage: 77
    assignment: HumV_RobH
    hand: left
    table_side: front
    robot_start: [-0.6085, -0.4585, 0.0997, -2.2611, 0.09, 1.6726, 0.1401]
    robot_profile: {position: [0.4288, -0.2533, 0.01], quaternion: [0.983577, 0.0, 0.0, -0.18049]}
    human_profile: {position: [0.5839, 0.0571, 0.3806], quaternion: [0.007253, -0.678693, -0.00303, 0.73438]}
    seed: 699136359
  - name: rnd_s1_021        # start posture D moved, drawn 1 time to be reachable
    group: random
    task: T
    t_percentage: 87
    assignment: HumH_RobV
    hand: left
    table_side: side
    robot_start: [-0.0248, -0.3647, -0.0368, -1.5697, 0.0691, 1.3273, 0.7704]
    robot_profile: {position: [0.4843, 0.1434, 0.01], quaternion: [0.982205, 0.0, 0.0, 0.187812]}
    human_profile: {position: [0.4134, -0.4154, 0.231], quaternion: [0.992833, -0.063069, 0.08538, 0.054919]}
    seed: 907861048
  - name: rnd_s1_022        # start posture F moved, drawn 1 time to be reachable
    group: random
    task: L
    t_percentage: 0
    assignment: HumV_RobH
    hand: right
    table_side: front
    robot_start: [-0.3958, -0.2276, -0.2721, -1.9708, 0.0714, 1.7358, 0.389]
    robot_profile: {position: [0.4231, -0.2707, 0.01], quaternion: [0.998485, 0.0, 0.0, 0.055018]}
    human_profile: {position: [0.6321, 0.0368, 0.3856], quaternion: [0.037462, -0.671423, 0.018336, 0.7399]}
    seed: 1401931653
  - name: rnd_s1_023        # start posture E moved, drawn 1 time to be reachable
    group: random
    task: T
    t_percentage: 53
    assignment: HumV_RobH
    hand: left
    table_side: front
    robot_start: [0.2537, -0.9388, 0.2471, -2.458, 0.0519, 1.8997, 1.1252]
    robot_profile: {position: [0.4148, -0.2569, 0.01], quaternion: [0.99749, 0.0, 0.0, 0.07081]}
    human_profile: {position: [0.6292, 0.0391, 0.3838], quaternion: [0.055599, -0.701737, 0.082938, 0.705404]}
    seed: 1549439845
  - name: rnd_s1_024        # start posture A moved, drawn 1 time to be reachable
    group: random
    task: L
    t_percentage: 0
    assignment: HumV_RobH
    hand: left
    table_side: front
    robot_start: [-0.0011, -0.8094, -0.0941, -2.288, -0.0229, 1.653, 0.8292]
    robot_profile: {position: [0.475, -0.281, 0.01], quaternion: [0.970145, 0.0, 0.0, 0.242524]}
    human_profile: {position: [0.634, 0.0231, 0.3812], quaternion: [0.05279, 0.720109, 0.170005, -0.670638]}
    seed: 1692124525
  - name: rnd_s1_025        # start posture E moved, drawn 1 time to be reachable
    group: random
    task: L
    t_percentage: 0
    assignment: HumH_RobV
    hand: left
    table_side: side
    robot_start: [0.2793, -0.8451, 0.2824, -2.5749, 0.0938, 1.7853, 1.0529]
    robot_profile: {position: [0.5248, 0.1706, 0.01], quaternion: [0.969321, 0.0, 0.0, 0.245797]}
    human_profile: {position: [0.3927, -0.4074, 0.2478], quaternion: [0.998221, -0.015978, -0.056927, 0.007684]}
    seed: 678282006
  - name: rnd_s1_026        # start posture B moved, drawn 1 time to be reachable
    group: random
    task: L
    t_percentage: 0
    assignment: HumH_RobV
    hand: left
    table_side: side
    robot_start: [-0.763, -0.4857, 0.087, -2.2769, 0.0604, 1.6624, 0.2629]
    robot_profile: {position: [0.5008, 0.1529, 0.01], quaternion: [0.984604, 0.0, 0.0, -0.174799]}
    human_profile: {position: [0.4245, -0.4691, 0.2452], quaternion: [0.995471, -0.017318, 0.045816, -0.081477]}
    seed: 1988285004
  - name: rnd_s1_027        # start posture A moved, drawn 1 time to be reachable
    group: random
    task: T
    t_percentage: 7
    assignment: HumH_RobV
    hand: right
    table_side: side
    robot_start: [0.0434, -0.7739, -0.0683, -2.4153, -0.065, 1.639, 0.7766]
    robot_profile: {position: [0.4825, 0.1832, 0.01], quaternion: [0.981211, 0.0, 0.0, -0.192935]}
    human_profile: {position: [0.5696, -0.3773, 0.2491], quaternion: [0.164795, 0.026374, -0.023676, -0.985691]}
    seed: 575121203
  - name: rnd_s1_028        # start posture F moved, drawn 1 time to be reachable
    group: random
    task: T
    t_percentage: 84
    assignment: HumH_RobV
    hand: left
    table_side: side
    robot_start: [-0.3575, -0.2805, -0.1121, -1.988, 0.1075, 1.7742, 0.5249]
    robot_profile: {position: [0.5067, 0.135, 0.01], quaternion: [0.99386, 0.0, 0.0, 0.110642]}
    human_profile: {position: [0.436, -0.4403, 0.2018], quaternion: [0.995704, 0.000174, 0.00506, -0.092457]}
    seed: 1606638152
  - name: rnd_s1_029        # start posture A moved, drawn 1 time to be reachable
    group: random
    task: T
    t_percentage: 37
    assignment: HumV_RobH
    hand: right
    table_side: front
    robot_start: [-0.0406, -0.7822, -0.0587, -2.3338, 0.0215, 1.6312, 0.7991]
    robot_profile: {position: [0.463, -0.212, 0.01], quaternion: [0.966825, 0.0, 0.0, 0.255438]}
    human_profile: {position: [0.6414, 0.0608, 0.3478], quaternion: [0.132986, 0.71299, -0.046381, -0.686883]}
    seed: 2129670840
  - name: rnd_s1_030        # start posture A moved, drawn 1 time to be reachable
    group: random
    task: T
    t_percentage: 14
    assignment: HumV_RobH
    hand: right
    table_side: front
    robot_start: [-0.04, -0.8269, 0.0586, -2.4288, -0.0843, 1.4836, 0.8631]
    robot_profile: {position: [0.4295, -0.2755, 0.01], quaternion: [0.999882, 0.0, 0.0, -0.015346]}
    human_profile: {position: [0.6469, 0.0493, 0.3967], quaternion: [0.029797, -0.674264, -0.021649, 0.737572]}
    seed: 1441950271
  - name: rnd_s1_031        # start posture F moved, drawn 1 time to be reachable
    group: random
    task: L
    t_percentage: 0
    assignment: HumH_RobV
    hand: left
    table_side: side
    robot_start: [-0.434, -0.3312, -0.1458, -1.9196, 0.0611, 1.7334, 0.3848]
    robot_profile: {position: [0.4659, 0.1629, 0.01], quaternion: [0.998521, 0.0, 0.0, 0.054362]}
    human_profile: {position: [0.3889, -0.4104, 0.2006], quaternion: [0.986147, 0.018704, -0.029885, -0.162085]}
    seed: 1206152387
  - name: rnd_s1_032        # start posture B moved, drawn 1 time to be reachable
    group: random
    task: L
    t_percentage: 0
    assignment: HumH_RobV
    hand: right
    table_side: side
    robot_start: [-0.6599, -0.4175, 0.022, -2.1256, 0.1132, 1.7481, 0.143]
    robot_profile: {position: [0.4991, 0.1789, 0.01], quaternion: [0.999647, 0.0, 0.0, -0.026555]}
    human_profile: {position: [0.5141, -0.3109, 0.2494], quaternion: [0.078073, 0.125252, 0.002602, 0.989045]}
    seed: 1029905446
  - name: rnd_s1_033        # start posture C moved, drawn 1 time to be reachable
    group: random
    task: T
    t_percentage: 64
    assignment: HumV_RobH
    hand: right
    table_side: front
    robot_start: [0.665, -0.3293, -0.1491, -2.2848, -0.2077, 1.9916, 1.1745]
    robot_profile: {position: [0.4729, -0.26, 0.01], quaternion: [0.972064, 0.0, 0.0, 0.234717]}
    human_profile: {position: [0.6497, 0.0423, 0.3419], quaternion: [0.106685, 0.636729, 0.072556, -0.760217]}
    seed: 1431858934
  - name: rnd_s1_034        # start posture D moved, drawn 1 time to be reachable
    group: random
    task: T
    t_percentage: 83
    assignment: HumV_RobH
    hand: left
    table_side: front
    robot_start: [-0.0451, -0.3372, -0.004, -1.625, -0.0123, 1.3832, 0.7713]
    robot_profile: {position: [0.4452, -0.2298, 0.01], quaternion: [0.992861, 0.0, 0.0, -0.11928]}
    human_profile: {position: [0.5817, 0.0876, 0.3434], quaternion: [0.170306, -0.698672, 0.064665, 0.691862]}
    seed: 850898284
  - name: rnd_s1_035        # start posture B moved, drawn 1 time to be reachable
    group: random
    task: T
    t_percentage: 76
    assignment: HumV_RobH
    hand: left
    table_side: front
    robot_start: [-0.6744, -0.4562, 0.1727, -2.201, 0.069, 1.6667, 0.2704]
    robot_profile: {position: [0.4162, -0.2726, 0.01], quaternion: [0.999051, 0.0, 0.0, -0.043552]}
    human_profile: {position: [0.6128, 0.048, 0.3544], quaternion: [0.113669, -0.694034, 0.078992, 0.70651]}
    seed: 554862722
  - name: rnd_s1_036        # start posture C moved, drawn 1 time to be reachable
    group: random
    task: T
    t_percentage: 20
    assignment: HumV_RobH
    hand: left
    table_side: front
    robot_start: [0.6758, -0.3894, -0.1824, -2.2879, -0.133, 2.0741, 1.1301]
    robot_profile: {position: [0.4378, -0.2281, 0.01], quaternion: [0.998452, 0.0, 0.0, 0.055614]}
    human_profile: {position: [0.5937, 0.0632, 0.3961], quaternion: [0.084432, -0.637413, 0.132031, 0.754416]}
    seed: 393960700
  - name: rnd_s1_037        # start posture D moved, drawn 1 time to be reachable
    group: random
    task: T
    t_percentage: 30
    assignment: HumV_RobH
    hand: right
    table_side: front
    robot_start: [-0.0829, -0.2602, -0.054, -1.5506, 0.0158, 1.4323, 0.8593]
    robot_profile: {position: [0.4404, -0.2825, 0.01], quaternion: [0.998373, 0.0, 0.0, 0.057021]}
    human_profile: {position: [0.6342, 0.0259, 0.3982], quaternion: [0.005933, 0.730477, 0.143149, -0.66774]}
    seed: 976301096
  - name: rnd_s1_038        # start posture D moved, drawn 1 time to be reachable
    group: random
    task: L
    t_percentage: 0
    assignment: HumV_RobH
    hand: left
    table_side: front
    robot_start: [0.0296, -0.2057, 0.0969, -1.6649, 0.025, 1.4921, 0.7514]
    robot_profile: {position: [0.48, -0.2156, 0.01], quaternion: [0.985576, 0.0, 0.0, 0.169234]}
    human_profile: {position: [0.6342, 0.0197, 0.3623], quaternion: [0.081717, -0.699764, 0.10044, 0.702541]}
    seed: 644742659
  - name: rnd_s1_039        # start posture B moved, drawn 2 times to be reachable
    group: random
    task: T
    t_percentage: 20
    assignment: HumV_RobH
    hand: left
    table_side: front
    robot_start: [-0.7081, -0.5475, 0.0485, -2.1556, 0.1387, 1.7029, 0.1853]
    robot_profile: {position: [0.4786, -0.2765, 0.01], quaternion: [0.998355, 0.0, 0.0, 0.057334]}
    human_profile: {position: [0.6554, 0.0479, 0.3406], quaternion: [0.030963, 0.700191, 0.14114, -0.69918]}
    seed: 431548244
  - name: rnd_s1_040        # start posture E moved, drawn 1 time to be reachable
    group: random
    task: T
    t_percentage: 17
    assignment: HumH_RobV
    hand: left
    table_side: front
    robot_start: [0.3206, -0.9138, 0.304, -2.5485, 0.2274, 1.7851, 1.1225]
    robot_profile: {position: [0.461, 0.2415, 0.01], quaternion: [0.978556, 0.0, 0.0, -0.205979]}
    human_profile: {position: [0.5201, -0.0825, 0.2098], quaternion: [0.580835, 0.021015, -0.023739, 0.813403]}
    seed: 613934070
  - name: rnd_s1_041        # start posture F moved, drawn 1 time to be reachable
    group: random
    task: L
    t_percentage: 0
    assignment: HumH_RobV
    hand: right
    table_side: side
    robot_start: [-0.3292, -0.2557, -0.1801, -1.903, 0.1313, 1.7003, 0.5322]
    robot_profile: {position: [0.5201, 0.1361, 0.01], quaternion: [0.994398, 0.0, 0.0, -0.105698]}
    human_profile: {position: [0.5435, -0.3309, 0.2436], quaternion: [0.055538, 0.014727, 0.03337, 0.99779]}
    seed: 1191650681
  - name: rnd_s1_042        # start posture C moved, drawn 1 time to be reachable
    group: random
    task: T
    t_percentage: 73
    assignment: HumH_RobV
    hand: right
    table_side: front
    robot_start: [0.5687, -0.4246, -0.0501, -2.2604, -0.2461, 2.0241, 1.2685]
    robot_profile: {position: [0.4257, -0.1587, 0.01], quaternion: [0.998036, 0.0, 0.0, 0.062641]}
    human_profile: {position: [0.5601, 0.1303, 0.2461], quaternion: [0.753938, -0.019854, 0.073355, -0.652535]}
    seed: 168869683
  - name: rnd_s1_043        # start posture B moved, drawn 1 time to be reachable
    group: random
    task: L
    t_percentage: 0
    assignment: HumV_RobH
    hand: left
    table_side: front
    robot_start: [-0.731, -0.5704, 0.1957, -2.1487, 0.0931, 1.6529, 0.2108]
    robot_profile: {position: [0.4181, -0.2226, 0.01], quaternion: [0.984641, 0.0, 0.0, -0.174589]}
    human_profile: {position: [0.6436, 0.0755, 0.3675], quaternion: [0.006628, 0.729956, 0.009966, -0.683389]}
    seed: 3323775
  - name: rnd_s1_044        # start posture A moved, drawn 1 time to be reachable
    group: random
    task: T
    t_percentage: 93
    assignment: HumH_RobV
    hand: left
    table_side: side
    robot_start: [0.0331, -0.8276, 0.0061, -2.2829, -0.0826, 1.6574, 0.8163]
    robot_profile: {position: [0.4832, 0.1632, 0.01], quaternion: [0.99998, 0.0, 0.0, -0.006324]}
    human_profile: {position: [0.4202, -0.4147, 0.2106], quaternion: [0.999621, 0.006716, 0.026507, 0.003152]}
    seed: 1984871441
  - name: rnd_s1_045        # start posture B moved, drawn 1 time to be reachable
    group: random
    task: T
    t_percentage: 47
    assignment: HumV_RobH
    hand: left
    table_side: front
    robot_start: [-0.6405, -0.5823, 0.0023, -2.1954, 0.0825, 1.8378, 0.2277]
    robot_profile: {position: [0.4294, -0.2444, 0.01], quaternion: [0.974415, 0.0, 0.0, -0.224756]}
    human_profile: {position: [0.6309, 0.028, 0.3829], quaternion: [0.068539, -0.765725, 0.05307, 0.6373]}
    seed: 1184959231
  - name: rnd_s1_046        # start posture C moved, drawn 1 time to be reachable
    group: random
    task: L
    t_percentage: 0
    assignment: HumV_RobH
    hand: left
    table_side: front
    robot_start: [0.5675, -0.4126, -0.1533, -2.3695, -0.1336, 2.0846, 1.1649]
    robot_profile: {position: [0.4605, -0.2268, 0.01], quaternion: [0.999992, 0.0, 0.0, -0.00399]}
    human_profile: {position: [0.6564, 0.051, 0.3631], quaternion: [0.057673, 0.654986, 0.023318, -0.753076]}
    seed: 1191408505
  - name: rnd_s1_047        # start posture D moved, drawn 1 time to be reachable
    group: random
    task: L
    t_percentage: 0
    assignment: HumH_RobV
    hand: left
    table_side: front
    robot_start: [-0.0863, -0.3808, 0.0708, -1.5625, 0.0704, 1.4917, 0.8258]
    robot_profile: {position: [0.4654, 0.2876, 0.01], quaternion: [0.988269, 0.0, 0.0, -0.152724]}
    human_profile: {position: [0.5198, -0.0705, 0.2091], quaternion: [0.625602, 0.122708, -0.003577, 0.770423]}
    seed: 1190959227
  - name: rnd_s1_048        # start posture A moved, drawn 1 time to be reachable
    group: random
    task: L
    t_percentage: 0
    assignment: HumH_RobV
    hand: right
    table_side: front
    robot_start: [-0.0904, -0.7657, 0.0814, -2.3933, 0.0611, 1.4875, 0.8602]
    robot_profile: {position: [0.4747, -0.1448, 0.01], quaternion: [0.9934, 0.0, 0.0, -0.114705]}
    human_profile: {position: [0.5669, 0.1267, 0.2063], quaternion: [0.774949, -0.089418, 0.027971, -0.625041]}
    seed: 1697633522
  - name: rnd_s1_049        # start posture C moved, drawn 1 time to be reachable
    group: random
    task: L
    t_percentage: 0
    assignment: HumH_RobV
    hand: right
    table_side: front
    robot_start: [0.5527, -0.4404, -0.1415, -2.315, -0.2445, 1.9913, 1.1786]
    robot_profile: {position: [0.4493, -0.184, 0.01], quaternion: [0.997761, 0.0, 0.0, 0.066873]}
    human_profile: {position: [0.5193, 0.1475, 0.2579], quaternion: [0.764193, -0.017205, 0.011337, -0.644658]}
    seed: 1560558674
  - name: rnd_s1_050        # start posture C moved, drawn 1 time to be reachable
    group: random
    task: L
    t_percentage: 0
    assignment: HumH_RobV
    hand: right
    table_side: side
    robot_start: [0.518, -0.3996, -0.0639, -2.2045, -0.2288, 1.9957, 1.152]
    robot_profile: {position: [0.513, 0.1488, 0.01], quaternion: [0.968822, 0.0, 0.0, -0.247756]}
    human_profile: {position: [0.5185, -0.3293, 0.2491], quaternion: [0.099456, 0.008604, -0.120049, -0.987736]}
    seed: 2084100257
  - name: rnd_s1_051        # start posture F moved, drawn 1 time to be reachable
    group: random
    task: L
    t_percentage: 0
    assignment: HumH_RobV
    hand: left
    table_side: angle
    robot_start: [-0.3922, -0.1939, -0.2571, -1.8757, -0.0258, 1.6726, 0.4095]
    robot_profile: {position: [0.3913, -0.2526, 0.01], quaternion: [0.995032, 0.0, 0.0, 0.099551]}
    human_profile: {position: [0.5156, 0.1749, 0.2021], quaternion: [0.889968, -0.036639, -0.025925, 0.45381]}
    seed: 300715323
  - name: rnd_s1_052        # start posture A moved, drawn 1 time to be reachable
    group: random
    task: T
    t_percentage: 7
    assignment: HumH_RobV
    hand: left
    table_side: angle
    robot_start: [-0.0719, -0.7215, 0.0454, -2.4415, -0.0887, 1.4946, 0.8781]
    robot_profile: {position: [0.4221, -0.2496, 0.01], quaternion: [0.983998, 0.0, 0.0, 0.178178]}
    human_profile: {position: [0.5476, 0.119, 0.2083], quaternion: [0.922013, 0.045671, -0.083592, 0.375257]}
    seed: 1428528328
  - name: rnd_s1_053        # start posture B moved, drawn 1 time to be reachable
    group: random
    task: L
    t_percentage: 0
    assignment: HumH_RobV
    hand: right
    table_side: angle
    robot_start: [-0.6381, -0.4113, 0.0845, -2.2677, 0.165, 1.8077, 0.2561]
    robot_profile: {position: [0.4789, 0.1602, 0.01], quaternion: [0.971562, 0.0, 0.0, 0.236783]}
    human_profile: {position: [0.6317, -0.1824, 0.2517], quaternion: [0.37499, 0.027255, 0.001294, -0.926627]}
    seed: 1357210879
  - name: rnd_s1_054        # start posture A moved, drawn 1 time to be reachable
    group: random
    task: L
    t_percentage: 0
    assignment: HumH_RobV
    hand: right
    table_side: angle
    robot_start: [0.0249, -0.8716, -0.0268, -2.3929, -0.0829, 1.506, 0.8167]
    robot_profile: {position: [0.4729, 0.1688, 0.01], quaternion: [0.996309, 0.0, 0.0, -0.08584]}
    human_profile: {position: [0.5683, -0.1291, 0.2359], quaternion: [0.414558, 0.074164, -0.047405, -0.905756]}
    seed: 2141717776
  - name: rnd_s1_055        # start posture E moved, drawn 1 time to be reachable
    group: random
    task: L
    t_percentage: 0
    assignment: HumH_RobV
    hand: left
    table_side: side
    robot_start: [0.2981, -0.9267, 0.1797, -2.6046, 0.1253, 1.8051, 1.1796]
    robot_profile: {position: [0.4829, 0.1572, 0.01], quaternion: [0.996721, 0.0, 0.0, -0.080912]}
    human_profile: {position: [0.4071, -0.4365, 0.2358], quaternion: [0.988129, -0.082078, 0.030139, -0.126317]}
    seed: 958308472
  - name: rnd_s1_056        # start posture A moved, drawn 1 time to be reachable
    group: random
    task: T
    t_percentage: 61
    assignment: HumH_RobV
    hand: left
    table_side: front
    robot_start: [0.0732, -0.8641, -0.0247, -2.4267, 0.0297, 1.508, 0.7991]
    robot_profile: {position: [0.4443, 0.2453, 0.01], quaternion: [0.983669, 0.0, 0.0, 0.179988]}
    human_profile: {position: [0.5795, -0.0678, 0.2451], quaternion: [0.681252, 0.071485, -0.10262, 0.721287]}
    seed: 1222895051
  - name: rnd_s1_057        # start posture F moved, drawn 1 time to be reachable
    group: random
    task: L
    t_percentage: 0
    assignment: HumV_RobH
    hand: left
    table_side: front
    robot_start: [-0.2993, -0.2384, -0.1911, -2.0279, 0.0807, 1.7644, 0.3613]
    robot_profile: {position: [0.4585, -0.2177, 0.01], quaternion: [0.999104, 0.0, 0.0, -0.042325]}
    human_profile: {position: [0.622, 0.0448, 0.3532], quaternion: [0.049189, 0.657011, 0.117342, -0.743067]}
    seed: 281194745
  - name: rnd_s1_058        # start posture E moved, drawn 1 time to be reachable
    group: random
    task: T
    t_percentage: 63
    assignment: HumV_RobH
    hand: left
    table_side: front
    robot_start: [0.3144, -0.9183, 0.2266, -2.6264, 0.1526, 1.8746, 1.1943]
    robot_profile: {position: [0.4313, -0.231, 0.01], quaternion: [0.996347, 0.0, 0.0, -0.0854]}
    human_profile: {position: [0.6324, 0.0163, 0.3521], quaternion: [0.052139, -0.691484, 0.096263, 0.714048]}
    seed: 1517486394
  - name: rnd_s1_059        # start posture C moved, drawn 1 time to be reachable
    group: random
    task: L
    t_percentage: 0
    assignment: HumV_RobH
    hand: left
    table_side: front
    robot_start: [0.5381, -0.2667, -0.1076, -2.2665, -0.1752, 1.9863, 1.2253]
    robot_profile: {position: [0.4273, -0.2782, 0.01], quaternion: [0.986812, 0.0, 0.0, -0.16187]}
    human_profile: {position: [0.5842, 0.0315, 0.3972], quaternion: [0.058346, -0.644139, -0.021008, 0.762391]}
    seed: 503055832
  - name: rnd_s1_060        # start posture E moved, drawn 1 time to be reachable
    group: random
    task: L
    t_percentage: 0
    assignment: HumV_RobH
    hand: left
    table_side: front
    robot_start: [0.295, -0.8498, 0.2808, -2.5324, 0.1867, 1.7526, 1.0899]
    robot_profile: {position: [0.471, -0.2376, 0.01], quaternion: [0.999017, 0.0, 0.0, -0.044325]}
    human_profile: {position: [0.5959, 0.0231, 0.3802], quaternion: [0.01813, 0.709774, -0.020568, -0.703896]}
    seed: 451899425
  - name: rnd_s1_061        # start posture C moved, drawn 1 time to be reachable
    group: random
    task: L
    t_percentage: 0
    assignment: HumV_RobH
    hand: left
    table_side: front
    robot_start: [0.6429, -0.3211, -0.1985, -2.3222, -0.2263, 2.0538, 1.1273]
    robot_profile: {position: [0.459, -0.2753, 0.01], quaternion: [0.983253, 0.0, 0.0, 0.182243]}
    human_profile: {position: [0.6424, 0.0168, 0.3462], quaternion: [0.136528, -0.624358, 0.05538, 0.767118]}
    seed: 429735539
  - name: rnd_s1_062        # start posture E moved, drawn 1 time to be reachable
    group: random
    task: L
    t_percentage: 0
    assignment: HumV_RobH
    hand: right
    table_side: front
    robot_start: [0.3152, -0.8008, 0.2204, -2.6129, 0.0597, 1.7879, 1.1836]
    robot_profile: {position: [0.4387, -0.2339, 0.01], quaternion: [0.988487, 0.0, 0.0, -0.151309]}
    human_profile: {position: [0.6248, 0.0462, 0.3985], quaternion: [0.015625, 0.687032, 0.06858, -0.723215]}
    seed: 1982499720
  - name: rnd_s1_063        # start posture C moved, drawn 1 time to be reachable
    group: random
    task: T
    t_percentage: 56
    assignment: HumH_RobV
    hand: right
    table_side: angle
    robot_start: [0.6434, -0.4402, -0.1048, -2.2226, -0.1894, 1.9272, 1.1723]
    robot_profile: {position: [0.4358, 0.227, 0.01], quaternion: [0.999027, 0.0, 0.0, 0.04411]}
    human_profile: {position: [0.5703, -0.1366, 0.245], quaternion: [0.283804, -0.099901, -0.024711, -0.953344]}
    seed: 372924575
  - name: rnd_s1_064        # start posture A moved, drawn 1 time to be reachable
    group: random
    task: L
    t_percentage: 0
    assignment: HumH_RobV
    hand: left
    table_side: front
    robot_start: [0.0527, -0.6903, -0.0957, -2.3106, 0.0877, 1.5106, 0.7965]
    robot_profile: {position: [0.4542, 0.2133, 0.01], quaternion: [0.993915, 0.0, 0.0, 0.11015]}
    human_profile: {position: [0.5222, -0.0842, 0.2462], quaternion: [0.590508, -0.013029, 0.116823, 0.798425]}
    seed: 1638420877
  - name: rnd_s1_065        # start posture A moved, drawn 1 time to be reachable
    group: random
    task: L
    t_percentage: 0
    assignment: HumV_RobH
    hand: left
    table_side: front
    robot_start: [-0.0489, -0.7999, 0.0595, -2.4259, 0.0241, 1.6652, 0.7532]
    robot_profile: {position: [0.4896, -0.2137, 0.01], quaternion: [0.973471, 0.0, 0.0, -0.228809]}
    human_profile: {position: [0.6301, 0.0348, 0.3963], quaternion: [0.150052, 0.662642, 0.086335, -0.728654]}
    seed: 391561525
  - name: rnd_s1_066        # start posture D moved, drawn 1 time to be reachable
    group: random
    task: L
    t_percentage: 0
    assignment: HumV_RobH
    hand: right
    table_side: front
    robot_start: [0.0244, -0.3514, -0.0485, -1.6823, 0.0128, 1.427, 0.7544]
    robot_profile: {position: [0.427, -0.274, 0.01], quaternion: [0.993951, 0.0, 0.0, 0.109821]}
    human_profile: {position: [0.6128, 0.0499, 0.3789], quaternion: [0.023159, -0.69638, 0.059997, 0.714786]}
    seed: 174716816
  - name: rnd_s1_067        # start posture D moved, drawn 1 time to be reachable
    group: random
    task: T
    t_percentage: 54
    assignment: HumH_RobV
    hand: left
    table_side: side
    robot_start: [0.0785, -0.285, 0.0832, -1.5382, -0.0012, 1.447, 0.8724]
    robot_profile: {position: [0.4738, 0.1136, 0.01], quaternion: [0.984794, 0.0, 0.0, -0.173728]}
    human_profile: {position: [0.4373, -0.3977, 0.2526], quaternion: [0.989362, -0.085287, 0.052141, -0.105691]}
    seed: 658655195
  - name: rnd_s1_068        # start posture F moved, drawn 1 time to be reachable
    group: random
    task: L
    t_percentage: 0
    assignment: HumH_RobV
    hand: left
    table_side: front
    robot_start: [-0.4028, -0.2521, -0.2518, -1.8892, 0.0323, 1.7192, 0.3724]
    robot_profile: {position: [0.4801, 0.2852, 0.01], quaternion: [0.985491, 0.0, 0.0, 0.169731]}
    human_profile: {position: [0.5153, -0.1009, 0.2274], quaternion: [0.755388, -0.027438, -0.002014, 0.6547]}
    seed: 657102284
  - name: rnd_s1_069        # start posture B moved, drawn 1 time to be reachable
    group: random
    task: L
    t_percentage: 0
    assignment: HumV_RobH
    hand: left
    table_side: front
    robot_start: [-0.6351, -0.512, 0.0267, -2.2628, 0.1434, 1.7951, 0.2529]
    robot_profile: {position: [0.4829, -0.276, 0.01], quaternion: [0.996438, 0.0, 0.0, 0.084334]}
    human_profile: {position: [0.5957, 0.0818, 0.3649], quaternion: [0.004356, -0.750082, 0.010484, 0.661247]}
    seed: 1052581606
  - name: rnd_s1_070        # start posture E moved, drawn 1 time to be reachable
    group: random
    task: L
    t_percentage: 0
    assignment: HumV_RobH
    hand: left
    table_side: front
    robot_start: [0.4229, -0.9309, 0.2276, -2.5674, 0.2086, 1.851, 1.0693]
    robot_profile: {position: [0.4106, -0.2628, 0.01], quaternion: [0.99942, 0.0, 0.0, 0.034061]}
    human_profile: {position: [0.5915, 0.0579, 0.3588], quaternion: [0.008235, -0.717275, -0.02995, 0.696098]}
    seed: 2022852596
  - name: rnd_s1_071        # start posture C moved, drawn 1 time to be reachable
    group: random
    task: L
    t_percentage: 0
    assignment: HumV_RobH
    hand: right
    table_side: front
    robot_start: [0.5738, -0.4253, -0.109, -2.2433, -0.2183, 2.0049, 1.1294]
    robot_profile: {position: [0.4211, -0.2829, 0.01], quaternion: [0.9865, 0.0, 0.0, 0.163763]}
    human_profile: {position: [0.6025, 0.0841, 0.3426], quaternion: [0.059713, -0.708564, -0.08436, 0.698036]}
    seed: 1581703912
  - name: rnd_s1_072        # start posture B moved, drawn 1 time to be reachable
    group: random
    task: L
    t_percentage: 0
    assignment: HumH_RobV
    hand: right
    table_side: front
    robot_start: [-0.7936, -0.4712, 0.1948, -2.2294, 0.1242, 1.8307, 0.1699]
    robot_profile: {position: [0.4107, -0.1193, 0.01], quaternion: [0.997466, 0.0, 0.0, -0.071141]}
    human_profile: {position: [0.5255, 0.1049, 0.2501], quaternion: [0.586681, -0.008537, -0.034966, -0.809018]}
    seed: 798187667
  - name: rnd_s1_073        # start posture C moved, drawn 1 time to be reachable
    group: random
    task: L
    t_percentage: 0
    assignment: HumV_RobH
    hand: left
    table_side: front
    robot_start: [0.5085, -0.3392, -0.0294, -2.3493, -0.1373, 2.0442, 1.2114]
    robot_profile: {position: [0.4531, -0.2619, 0.01], quaternion: [0.978714, 0.0, 0.0, -0.205229]}
    human_profile: {position: [0.5991, 0.0679, 0.3658], quaternion: [0.043884, -0.710132, 0.010986, 0.702614]}
    seed: 818596715
  - name: rnd_s1_074        # start posture E moved, drawn 1 time to be reachable
    group: random
    task: T
    t_percentage: 76
    assignment: HumH_RobV
    hand: left
    table_side: side
    robot_start: [0.4481, -0.8231, 0.284, -2.5096, 0.2295, 1.8292, 1.1044]
    robot_profile: {position: [0.4817, 0.1753, 0.01], quaternion: [0.993283, 0.0, 0.0, 0.11571]}
    human_profile: {position: [0.369, -0.4092, 0.2487], quaternion: [0.996303, -0.037684, 0.047168, 0.061119]}
    seed: 239960234
  - name: rnd_s1_075        # start posture D moved, drawn 1 time to be reachable
    group: random
    task: L
    t_percentage: 0
    assignment: HumH_RobV
    hand: left
    table_side: front
    robot_start: [-0.0956, -0.2502, 0.0591, -1.6866, 0.028, 1.4221, 0.7223]
    robot_profile: {position: [0.4345, 0.2118, 0.01], quaternion: [0.981058, 0.0, 0.0, 0.193717]}
    human_profile: {position: [0.5795, -0.1167, 0.2255], quaternion: [0.607752, 0.057766, -0.037424, 0.791138]}
    seed: 1037723526
  - name: rnd_s1_076        # start posture B moved, drawn 1 time to be reachable
    group: random
    task: T
    t_percentage: 38
    assignment: HumH_RobV
    hand: right
    table_side: angle
    robot_start: [-0.6959, -0.5695, 0.1725, -2.2622, 0.0427, 1.8285, 0.2156]
    robot_profile: {position: [0.4305, 0.1659, 0.01], quaternion: [0.997375, 0.0, 0.0, 0.072416]}
    human_profile: {position: [0.561, -0.1503, 0.2351], quaternion: [0.292013, -0.018213, 0.022804, -0.955969]}
    seed: 1897494039
  - name: rnd_s1_077        # start posture C moved, drawn 1 time to be reachable
    group: random
    task: T
    t_percentage: 33
    assignment: HumV_RobH
    hand: left
    table_side: front
    robot_start: [0.6699, -0.3187, -0.0261, -2.2315, -0.175, 2.0791, 1.1665]
    robot_profile: {position: [0.4104, -0.2441, 0.01], quaternion: [0.979908, 0.0, 0.0, -0.199452]}
    human_profile: {position: [0.6468, 0.0182, 0.3922], quaternion: [0.038694, -0.723327, -0.096566, 0.682624]}
    seed: 1919237158
  - name: rnd_s1_078        # start posture C moved, drawn 1 time to be reachable
    group: random
    task: T
    t_percentage: 66
    assignment: HumV_RobH
    hand: right
    table_side: front
    robot_start: [0.6155, -0.3887, -0.1566, -2.2102, -0.2269, 2.0121, 1.1443]
    robot_profile: {position: [0.4489, -0.2804, 0.01], quaternion: [0.983896, 0.0, 0.0, 0.178742]}
    human_profile: {position: [0.6008, 0.0195, 0.345], quaternion: [0.010208, -0.697162, 0.069797, 0.713435]}
    seed: 895312070
  - name: rnd_s1_079        # start posture C moved, drawn 1 time to be reachable
    group: random
    task: T
    t_percentage: 37
    assignment: HumV_RobH
    hand: right
    table_side: front
    robot_start: [0.5849, -0.2703, -0.0951, -2.203, -0.2986, 1.9925, 1.2208]
    robot_profile: {position: [0.4542, -0.2209, 0.01], quaternion: [0.999995, 0.0, 0.0, 0.003006]}
    human_profile: {position: [0.6558, 0.0156, 0.3909], quaternion: [0.194116, -0.685613, 0.032128, 0.700872]}
    seed: 269814560
  - name: rnd_s1_080        # start posture F moved, drawn 1 time to be reachable
    group: random
    task: L
    t_percentage: 0
    assignment: HumH_RobV
    hand: right
    table_side: front
    robot_start: [-0.2532, -0.2544, -0.1144, -1.9827, 0.0477, 1.7653, 0.4434]
    robot_profile: {position: [0.445, -0.1809, 0.01], quaternion: [0.986343, 0.0, 0.0, -0.164704]}
    human_profile: {position: [0.5115, 0.1577, 0.255], quaternion: [0.698068, -0.042657, 0.089497, -0.709134]}
    seed: 849413122
  - name: rnd_s1_081        # start posture E moved, drawn 1 time to be reachable
    group: random
    task: T
    t_percentage: 16
    assignment: HumH_RobV
    hand: left
    table_side: angle
    robot_start: [0.3919, -0.885, 0.2205, -2.5731, 0.0551, 1.7579, 1.0647]
    robot_profile: {position: [0.4182, -0.2211, 0.01], quaternion: [0.998741, 0.0, 0.0, -0.050168]}
    human_profile: {position: [0.5576, 0.1501, 0.2526], quaternion: [0.879779, -0.101154, -0.001106, 0.464495]}
    seed: 808204841
  - name: rnd_s1_082        # start posture C moved, drawn 1 time to be reachable
    group: random
    task: L
    t_percentage: 0
    assignment: HumH_RobV
    hand: left
    table_side: front
    robot_start: [0.5803, -0.2797, -0.1594, -2.2613, -0.2784, 2.0292, 1.1196]
    robot_profile: {position: [0.4185, 0.2668, 0.01], quaternion: [0.969475, 0.0, 0.0, -0.24519]}
    human_profile: {position: [0.5821, -0.1327, 0.2306], quaternion: [0.596525, -0.018496, 0.120351, 0.793304]}
    seed: 57789130
  - name: rnd_s1_083        # start posture F moved, drawn 1 time to be reachable
    group: random
    task: T
    t_percentage: 6
    assignment: HumV_RobH
    hand: right
    table_side: front
    robot_start: [-0.2588, -0.327, -0.2983, -1.8804, -0.0156, 1.7995, 0.5046]
    robot_profile: {position: [0.4216, -0.2591, 0.01], quaternion: [0.976569, 0.0, 0.0, -0.215206]}
    human_profile: {position: [0.5914, 0.0209, 0.363], quaternion: [0.015573, 0.720087, 0.087272, -0.688197]}
    seed: 21219401
  - name: rnd_s1_084        # start posture E moved, drawn 1 time to be reachable
    group: random
    task: L
    t_percentage: 0
    assignment: HumH_RobV
    hand: left
    table_side: front
    robot_start: [0.3693, -0.8756, 0.1592, -2.5924, 0.1173, 1.9496, 1.1626]
    robot_profile: {position: [0.4668, 0.2805, 0.01], quaternion: [0.998452, 0.0, 0.0, -0.055619]}
    human_profile: {position: [0.5753, -0.1084, 0.2544], quaternion: [0.695488, -0.058853, 0.03172, 0.715421]}
    seed: 1917151370
  - name: rnd_s1_085        # start posture E moved, drawn 1 time to be reachable
    group: random
    task: T
    t_percentage: 8
    assignment: HumH_RobV
    hand: left
    table_side: front
    robot_start: [0.2867, -0.8554, 0.2429, -2.5518, 0.2093, 1.8191, 1.0847]
    robot_profile: {position: [0.48, 0.2103, 0.01], quaternion: [0.996584, 0.0, 0.0, 0.082581]}
    human_profile: {position: [0.5329, -0.0942, 0.2541], quaternion: [0.689971, 0.003617, -0.035073, 0.722977]}
    seed: 1709423735
  - name: rnd_s1_086        # start posture E moved, drawn 1 time to be reachable
    group: random
    task: T
    t_percentage: 26
    assignment: HumH_RobV
    hand: left
    table_side: side
    robot_start: [0.3851, -0.9865, 0.1529, -2.5185, 0.2478, 1.9312, 1.1463]
    robot_profile: {position: [0.4619, 0.1584, 0.01], quaternion: [0.973573, 0.0, 0.0, -0.228375]}
    human_profile: {position: [0.4392, -0.4205, 0.2414], quaternion: [0.999179, -0.024279, 0.032293, -0.003127]}
    seed: 100998683
  - name: rnd_s1_087        # start posture F moved, drawn 1 time to be reachable
    group: random
    task: L
    t_percentage: 0
    assignment: HumH_RobV
    hand: right
    table_side: front
    robot_start: [-0.3105, -0.2032, -0.2409, -1.969, -0.0278, 1.7729, 0.4942]
    robot_profile: {position: [0.4895, -0.1338, 0.01], quaternion: [0.992369, 0.0, 0.0, -0.123302]}
    human_profile: {position: [0.5414, 0.1401, 0.235], quaternion: [0.654996, -0.073987, 0.082262, -0.747488]}
    seed: 535619643
  - name: rnd_s1_088        # start posture E moved, drawn 1 time to be reachable
    group: random
    task: T
    t_percentage: 33
    assignment: HumV_RobH
    hand: left
    table_side: front
    robot_start: [0.3559, -0.9719, 0.2126, -2.4787, 0.2414, 1.7646, 1.1093]
    robot_profile: {position: [0.4149, -0.2228, 0.01], quaternion: [0.979511, 0.0, 0.0, -0.20139]}
    human_profile: {position: [0.5852, 0.0225, 0.3785], quaternion: [0.001065, -0.704857, -0.001099, 0.709348]}
    seed: 949179726
  - name: rnd_s1_089        # start posture B moved, drawn 1 time to be reachable
    group: random
    task: T
    t_percentage: 58
    assignment: HumV_RobH
    hand: right
    table_side: front
    robot_start: [-0.6722, -0.4032, 0.0486, -2.2133, 0.1506, 1.7361, 0.1133]
    robot_profile: {position: [0.4494, -0.2768, 0.01], quaternion: [0.999823, 0.0, 0.0, -0.018789]}
    human_profile: {position: [0.627, 0.0119, 0.3874], quaternion: [0.12691, 0.668142, 0.013992, -0.732997]}
    seed: 1971072456
  - name: rnd_s1_090        # start posture A moved, drawn 1 time to be reachable
    group: random
    task: L
    t_percentage: 0
    assignment: HumV_RobH
    hand: right
    table_side: front
    robot_start: [0.0451, -0.7091, 0.0616, -2.4296, 0.0547, 1.628, 0.8839]
    robot_profile: {position: [0.4156, -0.2101, 0.01], quaternion: [0.985105, 0.0, 0.0, -0.171955]}
    human_profile: {position: [0.5931, 0.0308, 0.3652], quaternion: [0.054563, 0.767858, 0.005435, -0.638269]}
    seed: 2126518438
  - name: rnd_s1_091        # start posture B moved, drawn 1 time to be reachable
    group: random
    task: T
    t_percentage: 62
    assignment: HumH_RobV
    hand: left
    table_side: side
    robot_start: [-0.7397, -0.5174, 0.0542, -2.1449, 0.0973, 1.7466, 0.1105]
    robot_profile: {position: [0.5387, 0.1232, 0.01], quaternion: [0.982646, 0.0, 0.0, -0.185492]}
    human_profile: {position: [0.3756, -0.3926, 0.2429], quaternion: [0.994941, -0.029069, -0.03615, -0.089114]}
    seed: 1741776223
  - name: rnd_s1_092        # start posture E moved, drawn 1 time to be reachable
    group: random
    task: L
    t_percentage: 0
    assignment: HumV_RobH
    hand: right
    table_side: front
    robot_start: [0.2759, -0.8412, 0.2826, -2.507, 0.1379, 1.8604, 1.0605]
    robot_profile: {position: [0.434, -0.2532, 0.01], quaternion: [0.999647, 0.0, 0.0, 0.026563]}
    human_profile: {position: [0.5981, 0.0596, 0.3775], quaternion: [0.05891, 0.730176, -0.053026, -0.678647]}
    seed: 1618632793
  - name: rnd_s1_093        # start posture F moved, drawn 1 time to be reachable
    group: random
    task: L
    t_percentage: 0
    assignment: HumV_RobH
    hand: left
    table_side: front
    robot_start: [-0.4267, -0.3075, -0.2111, -1.9496, 0.0199, 1.8059, 0.4368]
    robot_profile: {position: [0.4274, -0.2324, 0.01], quaternion: [0.971176, 0.0, 0.0, -0.238362]}
    human_profile: {position: [0.5951, 0.0298, 0.3639], quaternion: [0.014218, 0.657501, 0.036144, -0.752452]}
    seed: 1776272616
  - name: rnd_s1_094        # start posture C moved, drawn 1 time to be reachable
    group: random
    task: L
    t_percentage: 0
    assignment: HumV_RobH
    hand: right
    table_side: front
    robot_start: [0.572, -0.3678, -0.0559, -2.2379, -0.1191, 1.9954, 1.1707]
    robot_profile: {position: [0.4157, -0.2192, 0.01], quaternion: [0.999942, 0.0, 0.0, -0.010736]}
    human_profile: {position: [0.6196, 0.0715, 0.3794], quaternion: [0.051677, 0.650423, 0.109594, -0.749846]}
    seed: 62567570
  - name: rnd_s1_095        # start posture A moved, drawn 1 time to be reachable
    group: random
    task: L
    t_percentage: 0
    assignment: HumV_RobH
    hand: left
    table_side: front
    robot_start: [-0.0652, -0.7196, 0.0437, -2.281, -0.0803, 1.583, 0.7067]
    robot_profile: {position: [0.4135, -0.2768, 0.01], quaternion: [0.997908, 0.0, 0.0, -0.064653]}
    human_profile: {position: [0.624, 0.0831, 0.371], quaternion: [0.08197, -0.734621, -0.06612, 0.670254]}
    seed: 1343540463
  - name: rnd_s1_096        # start posture E moved, drawn 1 time to be reachable
    group: random
    task: L
    t_percentage: 0
    assignment: HumV_RobH
    hand: left
    table_side: front
    robot_start: [0.2888, -0.9348, 0.2379, -2.4745, 0.1083, 1.9362, 1.059]
    robot_profile: {position: [0.4182, -0.27, 0.01], quaternion: [0.980312, 0.0, 0.0, 0.197455]}
    human_profile: {position: [0.5838, 0.065, 0.3546], quaternion: [0.019333, -0.771798, 0.104302, 0.626957]}
    seed: 1025182742
  - name: rnd_s1_097        # start posture E moved, drawn 1 time to be reachable
    group: random
    task: L
    t_percentage: 0
    assignment: HumH_RobV
    hand: left
    table_side: angle
    robot_start: [0.325, -0.9098, 0.228, -2.5992, 0.2328, 1.8115, 1.0258]
    robot_profile: {position: [0.4361, -0.2843, 0.01], quaternion: [0.996319, 0.0, 0.0, -0.085727]}
    human_profile: {position: [0.5533, 0.1875, 0.2345], quaternion: [0.934182, -0.006756, -0.005541, 0.356689]}
    seed: 730978727
  - name: rnd_s1_098        # start posture A moved, drawn 1 time to be reachable
    group: random
    task: L
    t_percentage: 0
    assignment: HumV_RobH
    hand: right
    table_side: front
    robot_start: [0.071, -0.8506, -0.042, -2.4165, 0.0012, 1.5205, 0.7431]
    robot_profile: {position: [0.4846, -0.2566, 0.01], quaternion: [0.996312, 0.0, 0.0, 0.085806]}
    human_profile: {position: [0.5833, 0.0366, 0.3575], quaternion: [0.024136, -0.735983, -0.013049, 0.676444]}
    seed: 1748071777
  - name: rnd_s1_099        # start posture C moved, drawn 1 time to be reachable
    group: random
    task: T
    t_percentage: 37
    assignment: HumH_RobV
    hand: right
    table_side: angle
    robot_start: [0.6222, -0.3347, -0.1921, -2.3262, -0.2696, 1.9323, 1.2961]
    robot_profile: {position: [0.4206, 0.1956, 0.01], quaternion: [0.999435, 0.0, 0.0, -0.033616]}
    human_profile: {position: [0.6041, -0.1675, 0.2068], quaternion: [0.512482, 0.091219, 0.048696, -0.85245]}
    seed: 730563676
