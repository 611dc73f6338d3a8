# handover-studio parameters (see `handover-studio params list` for every entry)
model:
  urdf: "assets/robots/floka/floka.urdf"  # robot description (URDF); relative to the asset root
  frames:
    base: "base_link"  # robot base frame on the floor
    torso_upper: "torso_upper"  # top of the torso; arm chains start here
    handover_right: "handover_frame_right"  # right handover frame (arm chain tip)
    handover_left: "handover_frame_left"  # left handover frame (arm chain tip)
    ft_right: "ft_sensor_right"  # right wrist F/T sensor frame
    ft_left: "ft_sensor_left"  # left wrist F/T sensor frame
    head_base: "neck_link"  # head base frame (gaze neutral point)
    gaze: "eyes_tilt_link"  # origin of the robot's gaze ray
    camera_hands: "camera_hands_optical_frame"  # optical frame of the hand depth camera
    camera_faces: "camera_faces_optical_frame"  # optical frame of the face camera
  collision:
    padding: 0.005  # inflation of every collision shape [m] range 0..0.05
    allow_colliding_at_zero: true  # skip link pairs that already touch at the zero pose
    allowed_pairs: []  # extra link pairs never checked, as "a:b"
    internal_subtrees: ["handmount_right", "handmount_left"]  # links below each of these are not checked against each other (the hands)
object:
  length: 0.18  # object length [m] range 0.02..0.6
  radius: 0.025  # object radius [m] range 0.005..0.15
  mass: 0.2  # object mass [kg] range 0..3
sim:
  robot:
    rate: 1000  # physics and F/T sampling rate [Hz] range 200..5000
    joint_state_rate: 100  # rate of joint states sent to the stack [Hz] range 10..1000
    lift_height: 0.3  # z-lift position at the start [m] range 0..0.45
    stiffness: 1  # arm joint stiffness at the start (0 = fully compliant) range 0..1 (live)
    omega_stiff: 28  # series-elastic tracking bandwidth at stiffness 1 [rad/s] range 1..200
    omega_soft: 6  # series-elastic tracking bandwidth at stiffness 0 [rad/s] range 0.5..200
    damping_ratio: 0.45  # joint tracking damping ratio (below 1: ringing after stops) range 0.05..3 (live)
    max_acceleration: 8  # joint acceleration limit of arms and torso [rad/s^2] range 0.5..100
    hand_close_time: 2.4  # hand fully open to closed at full finger stiffness [s] range 0.2..10
    hand_close_time_soft: 3  # hand fully open to closed at reduced finger stiffness [s] range 0.2..10
    grasp_radius: 0.04  # object centre this close to the handover frame can be grasped [m] range 0.005..0.2
    grasp_angle: 0.7  # max angle between object axis and handover frame z for a grasp [rad] range 0.05..3.1416
  ft:
    hand_mass: 0.55  # mass below the F/T sensor (without object) [kg] range 0..5
    hand_com: [0, 0, 0.07]  # its centre of mass in the sensor frame [m] range -0.3..0.3
    force_noise: 0.05  # force noise, 1 sigma per axis [N] range 0..5 (live)
    torque_noise: 0.003  # torque noise, 1 sigma per axis [Nm] range 0..1 (live)
    bias_force: 0.3  # largest initial force bias per axis [N] range 0..20
    bias_torque: 0.02  # largest initial torque bias per axis [Nm] range 0..2
    drift_force: 0.02  # force bias random walk [N/sqrt(s)] range 0..2
    drift_torque: 0.001  # torque bias random walk [Nm/sqrt(s)] range 0..0.2
  camera:
    width: 424  # depth image width (424 or 848) [px] range 16..1920
    height: 240  # depth image height (240 or 480) [px] range 16..1080
    rate: 30  # frame rate [Hz] range 1..90
    fov_h: 1.5882496193148399  # horizontal field of view [rad] range 0.2..2.8
    fov_v: 1.1344640137963142  # vertical field of view [rad] range 0.2..2.8
    min_range: 0.2  # closest measurable depth [m] range 0.01..2
    max_range: 4  # farthest measurable depth [m] range 0.5..20
    noise_k: 0.0025  # depth noise: sigma = k * z^2 [1/m] range 0..0.1 (live)
    dropout: 0.005  # share of pixels lost at random range 0..1 (live)
    edge_dropout: 0.35  # chance to lose a pixel at a depth edge range 0..1 (live)
    edge_jump: 0.04  # depth step that makes an edge [m] range 0.001..1
    latency: 0.02  # capture to delivery [s] range 0..1
  detectors:
    skeleton_rate: 18  # skeleton and face detection rate [Hz] range 1..60
    latency_min: 0.3  # shortest detector latency [s] range 0..2
    latency_max: 0.4  # longest detector latency [s] range 0..2
    keypoint_noise: 0.015  # 3D keypoint noise (1 sigma) [m] range 0..0.5
    pixel_noise: 2.5  # 2D keypoint noise (1 sigma) [px] range 0..50
    max_distance: 4.5  # farthest detectable person [m] range 0.5..20
    lidar_rate: 10  # laser person tracker rate [Hz] range 1..100
    lidar_noise: 0.03  # laser person position noise [m] range 0..1
    lidar_range: 8  # laser person tracker range [m] range 1..50
  human:
    height_mean: 1.72  # body height mean [m] range 1.2..2.2
    height_sd: 0.08  # body height spread [m] range 0..0.3
    walk_speed: 1.1  # mean approach speed [m/s] range 0.2..2.5
    walk_speed_sd: 0.15  # approach speed spread [m/s] range 0..1
    stop_distance_mean: 1.16  # interpersonal distance where walking stops [m] range 0.5..3
    stop_distance_sd: 0.19  # its spread [m] range 0..1
    reach_distance_mean: 2.16  # distance where arm motion starts while walking [m] range 0.5..5
    reach_distance_sd: 0.42  # its spread [m] range 0..2
    reach_while_walking: 0.25  # share of givers starting the reach while walking range 0..1
    reach_duration_mean: 1.24  # reach duration mean [s] range 0.3..4
    reach_duration_sd: 0.28  # reach duration spread [s] range 0..2
    reach_skew: 0.04  # speed peak this share before half the reach range -0.2..0.2
    reach_curvature: 0.03  # sideways bow of the hand path [m] range 0..0.2
    otp_distance_mean: 0.65  # OTP in front of the giver [m] range 0.2..1.2
    otp_distance_sd: 0.08  # its spread [m] range 0..0.5
    otp_lateral: 0.1  # OTP offset to the giver's hand side [m] range -0.5..0.5
    otp_lateral_sd: 0.04  # its spread [m] range 0..0.3
    otp_height: 0.58  # OTP height as share of body height range 0.3..0.9
    otp_height_sd: 0.03  # its spread range 0..0.2
    initiative_delay: 0.43  # reaction time when the human has the initiative [s] range 0..3
    initiative_delay_sd: 0.15  # its spread [s] range 0..2
    load_transfer_time: 0.5  # first contact to full load [s] range 0.05..3
    release_delay: 0.25  # giver lets go this long after the other holds [s] range 0..3
    grasp_time: 0.25  # human hand closing on the object [s] range 0.05..2
    gentle_pull: 0.6  # unprompted pull force [N] range 0..5
    strong_force_min: 3  # deliberate push/pull, lowest [N] range 0..20
    strong_force_max: 8  # deliberate push/pull, highest [N] range 0..30
    force_rise_time: 0.05  # time constant of a push or pull building up (a tug) [s] range 0.01..2
    press_distance: 0.06  # a pushing giver presses the object into a robot hand this near [m] range 0..0.3
    retug_interval: 1  # a push or pull that did not work is repeated this often [s] range 0.2..10
    retug_pause: 0.2  # easing off before each repetition [s] range 0..2
    retug_ease: 0.3  # share of the force while easing off range 0..1
    retug_gain: 0.3  # each repetition this share harder range 0..2
    retug_max_factor: 2  # repetitions at most this times the first force range 1..5
    sway: 0.003  # hand sway while holding still [m] range 0..0.05
    meet_distance: 0.12  # a giver moves the object into a robot hand that stopped this close to it (0: never) [m] range 0..0.5
    patience: 20  # a person gives up after waiting this long [s] range 1..600
    settled_speed: 0.05  # a robot hand slower than this looks stopped to the person [m/s] range 0..0.5
    settled_time: 0.7  # the person meets a stopped robot hand, or steps in, after it stood this long [s] range 0..5
    step_in_after: 1.5  # the person steps closer not before this long after the own reach ended [s] range 0..10
    early_step: 0.25  # an in-motion person (giver or taker) steps this far towards the robot once the robot's reach comes (0: stands) [m] range 0..0.6
    retract_duration: 0.9  # hand retraction time [s] range 0.2..5
    mix_naive: 0.5  # weight of naive persons in a mix range 0..1
    mix_semi: 0.3  # weight of semi-experienced persons in a mix range 0..1
    mix_expert: 0.2  # weight of experts in a mix range 0..1
    naive:
      reaction_mean: 0.36  # reaction time mean [s] range -3..5
      reaction_sd: 1.09  # reaction time spread [s] range 0..5
      early_share: 0.05  # share taking the in-motion shortcut in a free transfer range 0..1
      test_share: 0  # share pulling the object away as the hand closes range 0..1
      no_force_share: 0.35  # share applying no force in a free transfer range 0..1
      delay_share: 0.05  # share introducing extra delays range 0..1
    semi:
      reaction_mean: -0.3  # reaction time mean [s] range -3..5
      reaction_sd: 1.38  # reaction time spread [s] range 0..5
      early_share: 0.3  # share taking the in-motion shortcut in a free transfer range 0..1
      test_share: 0.05  # share pulling the object away as the hand closes range 0..1
      no_force_share: 0.2  # share applying no force in a free transfer range 0..1
      delay_share: 0.1  # share introducing extra delays range 0..1
    expert:
      reaction_mean: 0.76  # reaction time mean [s] range -3..5
      reaction_sd: 1.86  # reaction time spread [s] range 0..5
      early_share: 0.6  # share taking the in-motion shortcut in a free transfer range 0..1
      test_share: 0.25  # share pulling the object away as the hand closes range 0..1
      no_force_share: 0.1  # share applying no force in a free transfer range 0..1
      delay_share: 0.3  # share introducing extra delays range 0..1
perception:
  start_distance: 1.2  # hand tracking starts when the person comes this close [m] range 0.3..5 (live)
  start_standing_distance: 2  # or stands still within this distance [m] range 0.3..5 (live)
  start_standing_speed: 0.5  # standing still: the person track slower than this, i.e. slowing to a stop [m/s] range 0..2 (live)
  tracker:
    backend: "organized"  # organised-cloud pipeline or PCL's generic one (one of: organized pcl)
    hand: "auto"  # hand picked at initialisation (one of: auto right left) (live)
    pick_margin: 0.1  # auto: at the initialisation the left hand only when this much nearer the robot than the right [m] range 0..1 (live)
    switch_margin: 0.15  # auto: the track switches to the other hand once it is this much nearer the robot [m] range 0..1 (live)
    crop_radius: 0.15  # first crop radius r [m] range 0.03..0.5 (live)
    inner_radius: 0.1  # second crop radius [m] range 0.02..0.5 (live)
    mean_shift_radius: 0.06  # mean-shift radius d_ms (eq 8.1) [m] range 0.01..0.3 (live)
    mean_shift_iterations: 8  # mean-shift steps range 1..50 (live)
    centre_radius: 0.1  # estimate = centroid of the points this close to the mean-shift result (0: off) [m] range 0..0.3 (live)
    tip_length: 0.09  # hand = centroid of the limb's last stretch away from the body (0: plain centroid) [m] range 0..0.3 (live)
    view_offset: 0.02  # the hand centre lies this much behind the visible surface [m] range 0..0.1 (live)
    neighbour_radius: 0.025  # normal/boundary neighbourhood [m] range 0.005..0.1 (live)
    boundary_angle: 1.5708  # angular gap that makes a boundary point [rad] range 0.3..3.1 (live)
    min_points: 12  # boundary points needed to move the track range 1..1000 (live)
    max_misses: 8  # frames without update before lost range 1..300 (live)
    max_speed: 3.5  # faster jumps are rejected [m/s] range 0.1..20 (live)
    velocity_smoothing: 0.5  # weight of the newest velocity estimate range 0.01..1 (live)
    recovery_every: 5  # recovery search every n-th frame range 1..100 (live)
    box_min: [0.3, -0.9, 0.45]  # handover box corner (base frame) [m] range -5..5 (live)
    box_max: [1.7, 0.9, 1.75]  # handover box corner (base frame) [m] range -5..5 (live)
    min_boundary_share: 0.2  # boundary share a hand-like region needs (recovery) range 0..1 (live)
    init_timeout: 2  # depth-only initialisation after this long without keypoints [s] range 0.1..60 (live)
    catchup_speed: 1.7  # queued frames processed per new frame while catching up range 1..100 (live)
    max_queue: 3  # depth frames kept while waiting for keypoints [s] range 0.1..30
    max_arm_reach: 0.85  # a track farther than this from its shoulder keypoint is rejected (slides onto the legs) [m] range 0.3..3 (live)
    arm_margin: 0.05  # nor one this much farther than the person's own arm: shoulder-elbow-wrist-hand from the keypoints, the median of the last 21 detections [m] range 0..1 (live)
    shoulder_max_age: 1.5  # shoulder keypoints older than this are not used for the arm-reach test [s] range 0..10 (live)
    drift_threshold: 0.12  # keypoints this far from the track at their capture time count as drift [m] range 0.02..2 (live)
    drift_detections: 2  # drifting detections in a row that restart the track from the keypoints range 1..100 (live)
    rewind: 0.6  # depth frames kept to re-track from a keypoint [s] range 0.1..5
    depth_recovery_after: 0.6  # while lost, the recovery searches the depth alone only once no hand keypoint was captured for this long: the keypoints re-initialise the track first (0: at once) [s] range 0..10 (live)
  self_filter:
    links: ["handmount_right", "right_index_proximal", "right_index_distal", "right_middle_proximal", "right_middle_distal", "right_ring_proximal", "right_ring_distal", "right_thumb_proximal", "right_thumb_distal", "right_forearm", "handmount_left", "left_index_proximal", "left_index_distal", "left_middle_proximal", "left_middle_distal", "left_ring_proximal", "left_ring_distal", "left_thumb_proximal", "left_thumb_distal", "left_forearm"]  # robot links whose collision shapes are cut out of the cloud
    margin: 0.015  # inflation of those shapes [m] range 0..0.2 (live)
    filter_object: true  # cut out the object while the robot carries it (live)
    object_margin: 0.008  # inflation of the carried object [m] range 0..0.2 (live)
prediction:
  otp:
    method: "integrated"  # predictor or baseline (one of: integrated current_hand constant_velocity) (live)
    wrist_weight: 0  # static OTP height: weight of the wrist height (eq 8.2: 0.65) range 0..1 (live)
    torso_weight: 0.8  # static OTP height: weight of the torso height (eq 8.2: 0.35) range 0..1.5 (live)
    distance_factor: 0.44  # static OTP distance: share of the hand's distance (eq 8.2) range 0..1 (live)
    distance_from: "body"  # static OTP distance as a share of the hand's (thesis), the torso's or the body's (person track) distance (one of: hand torso body) (live)
    lateral_share: 0.5  # static OTP offset: share of the wrist's offset from the torso kept (0: eq 8.2) range 0..1 (live)
    min_distance: 0.5  # static OTP distance: never closer to the receiver than this (0: eq 8.2) [m] range 0..1.5 (live)
    arm_reach: 0.8  # static OTP distance: never further in front of the person (torso or body) than this (0: eq 8.2) [m] range 0..1.5 (live)
    hand_wrist_gap: 0.25  # static OTP: a tracked hand this far from the wrist keypoint is taken for a false lock, the wrist stands in (0: never) [m] range 0..2 (live)
    default_duration: 1.24  # reach duration before the end-time updates [s] range 0.2..5 (live)
    min_tau: 0.12  # no dynamic prediction before this share of the reach range 0.01..0.9 (live)
    max_extent: 1.2  # longest believable predicted reach [m] range 0.1..5 (live)
    window: 7  # samples of the local speed/acceleration fit range 3..31 (live)
    update_at_speed_peak: true  # end-time update at the speed peak (eq 8.4) (live)
    update_at_acceleration_peaks: true  # end-time updates at the acceleration extrema (eq 8.7) (live)
    refit_onset: true  # with two extrema seen, t0 and tf from both (live)
    model_fit: true  # refine start and end time by a least-squares fit of the minimum-jerk model (live)
    end_after_motion: true  # the model fits end the reach no earlier than the hand was last seen moving along it (onset_speed) (live)
    model_fit_after: 0.25  # the model fit starts this long after the onset [s] range 0..3 (live)
    extremum_drop: 0.04  # a peak is taken once the signal fell this share below it range 0..0.5 (live)
    body_velocity_window: 0.6  # walking velocity: least-squares line through the person track over this long [s] range 0.1..3 (live)
    body_min_speed: 0.2  # a slower walking velocity counts as standing [m/s] range 0..1 (live)
    onset_speed: 0.15  # hand speed towards the robot that marks a reach [m/s] range 0.02..3 (live)
    onset_rest_speed: 0.08  # the onset is dated back to the last time below this speed [m/s] range 0..1 (live)
    onset_search: 0.25  # reach start fitted within this much around its first estimate [s] range 0..1 (live)
    onset_samples: 3  # samples above onset_speed in a row range 1..30 (live)
    onset_min_rise: 0.04  # minimum hand travel towards the robot for an onset [m] range 0..0.5 (live)
    presented_extent: 0.3  # a tracked hand this far in front of the person, towards the robot, held still, counts as the onset [m] range 0.05..2 (live)
    presented_near: 0.55  # a hand held still this close to the robot's torso (on the floor) is presented too, however far out from the person (0: off) [m] range 0..2 (live)
    presented_still: 0.04  # a presented hand stays within this of where it came to rest [m] range 0.005..0.3 (live)
    presented_at_rest: true  # presented_extent and presented_near are judged at where the hand rests and the person stood (their means since the hand came to rest), not where they are now (live)
    presented_time: 0.6  # a hand held out and still this long counts as the onset [s] range 0.05..10 (live)
    onset_moving_rise: 0.1  # hand travel needed for an onset when the hand was never seen at rest [m] range 0..1 (live)
    usable_after: 0.35  # t_s - t_0: the integrated OTP stays static before (eq 8.10) [s] range 0..3 (live)
    trust_radius: 0.2  # a dynamic OTP further than this from the static one weighs (radius / distance)^2 of eq 8.10's blend (0: the thesis) [m] range 0..2 (live)
    lock_distance: 0.06  # integrated OTP locks to the hand this close to it [m] range 0..0.5 (live)
    lock_min_tau: 0.5  # the closeness lock waits for this share of the reach range 0..2 (live)
    lock_tau: 0.75  # and locks at the latest at this share of the reach range 0.3..2 (live)
    lock_speed_share: 0.4  # either lock waits until the hand slowed below this share of its peak speed range 0..1 (live)
    hold_tau: 0.97  # a blend whose timing puts the reach this far through while the hand, at its newest sample, has not slowed below lock_speed_share of its peak (or was never seen moving) is contradicted by the hand: the integrated OTP holds its last value (0: never) range 0..2 (live)
    hold_time: 0.25  # the integrated OTP holds against such a timing for at most this long; a contradiction that lasts is the timing's to win [s] range 0..5 (live)
    jump_speed: 3  # a tracked step faster than this is the tracker jumping: no peak speed for the lock [m/s] range 0.5..50 (live)
    jump_restarts_onset: true  # before the reach onset, a jump discards the samples before it: they are another object's track, and no onset is found across the jump (live)
    fusion: "prior"  # eq 8.10 blends the dynamic OTP with the static one (blend), or with the minimum-jerk fit's end point, the static OTP its prior (prior) (one of: blend prior) (live)
    prior_along_sd: 0.09  # fusion prior: spread of the OTP around the static one along the receiver-person axis [m] range 0.005..2 (live)
    prior_across_sd: 0.08  # fusion prior: the same across the axis [m] range 0.005..2 (live)
    prior_vertical_sd: 0.07  # fusion prior: the same vertically [m] range 0.005..2 (live)
    sample_sd: 0.07  # fusion prior: spread of the tracked hand around the fitted minimum-jerk path [m] range 0.001..0.5 (live)
motion:
  receive_arm: "nearest"  # the arm that receives: the one on the OTP's side, or a fixed one (one of: nearest right left) (live)
  receive_arm_margin: 0  # with nearest: the left arm receives when the OTP is this far left of the torso centre [m] range -0.5..0.5 (live)
  bt:
    directory: "assets/trajectories"  # base-trajectory files (*.bt), relative to the asset root
    p_offset: [-0.05, 0, 0]  # approach offset added to the goal for the BT selection (eq 7.1), arm root frame [m] range -1..1 (live)
    ik_iterations: 200  # iterations of the goal-validation IK range 1..10000 (live)
    ik_damping: 0.05  # damping of the goal-validation IK [m] range 1e-04..1 (live)
    ik_tolerance: 0.01  # a goal the IK gets this close to is reachable [m] range 1e-04..0.2 (live)
    check_step: 0.02  # joint-space spacing of the base trajectory's collision check [rad] range 0.001..0.2 (live)
    fit_to_goal: true  # shift the BT's waypoints so that it ends on the goal (off: the thesis's fixed BT end, the adaption covers the gap) (live)
    fit_max_change: 0.6  # no joint is shifted further than this by the fit [rad] range 0..3 (live)
    refit_distance: 0.01  # the BT's waypoints still ahead are fitted again when the goal moved this far [m] range 0.001..0.5 (live)
  at:
    rate: 100  # adaption cycles per second [Hz] range 10..1000
    damping: 0.1  # lambda of the damped least squares (eq 7.5) range 1e-04..2 (live)
    goal_damping: 0.8  # share of the remaining goal error commanded per cycle range 0.01..1 (live)
    rotation_priority: 0.3  # gain of the orientation goal, solved in the position goal's null space (0: position only) range 0..1 (live)
    orientation_reserve: 0.3  # share of each joint's speed the position step leaves to the orientation goal range 0..0.9 (live)
    posture_gain: 1  # null-space pull of the adaption towards the base trajectory's final joints [1/s] range 0..20 (live)
    command_duration: 0.25  # time_from_start of each adaption command [s] range 0.02..2 (live)
    velocity_scale: 1  # runtime scale of the adaption's speed range 0..2 (live)
    joint_speed_limit: 0.15  # per-joint speed clamp of the adaption (safety) [rad/s] range 0.01..3 (live)
    orientation: "upright"  # hand orientation during the adaption (one of: keep_bt_end away_from_shoulder upright) (live)
    converge_distance: 0.045  # the reach is done this close to the goal [m] range 0.005..0.3 (live)
    timeout: 6  # a reach that has not converged after this long stops [s] range 0.5..60 (live)
    resume_delay: 0.3  # the stack takes a collision-stopped adaption up again after this (timeouts at once) [s] range 0..10 (live)
    clearance: 0.01  # the adapting arm keeps this far from the rest of the robot [m] range 0..0.2 (live)
    influence: 0.05  # below this gap to the body the adaption's approach is slowed (velocity damper) [m] range 0..0.5 (live)
    clearance_gain: 5  # the gap to the body may shrink at gain * (gap - clearance) [1/s] range 0..100 (live)
    blend_before_end: 0.2  # the adaption takes over this long before the base trajectory ends [s] range 0..1 (live)
  retreat:
    planning_time: 1  # planner budget per attempt [s] range 0.01..30 (live)
    attempts: 3  # planning attempts before a safe stop range 1..20 (live)
    resolution: 0.02  # joint-space step of the motion validity checks [rad] range 0.001..0.2 (live)
    speed: 0.55  # joint speed of the retreat [rad/s] range 0.01..3 (live)
    escape_radius: 0.25  # largest joint change the escape from a colliding start may make [rad] range 0..1 (live)
    ready_tolerance: 0.01  # the arm is in the ready pose when every joint is this close [rad] range 1e-04..0.2 (live)
transfer:
  force:
    lowpass_order: 3  # Butterworth low-pass order range 1..8
    lowpass_cutoff: 20  # -3 dB point of the force low-pass [Hz] range 1..200
    rate: 100  # force processing rate [Hz] range 10..1000
    sg_window: 13  # Savitzky-Golay window (odd) range 3..101
    sg_order: 2  # Savitzky-Golay polynomial order range 1..6
    threshold: 0.25  # force signal threshold [N/sample] range 0.01..10 (live)
    start_blank: 0.25  # no force trigger this soon after the monitoring starts with the reach (the arm's start jolt) [s] range 0..2 (live)
    carry_factor: 1.5  # threshold factor while the robot carries (a false trigger drops the object) range 1..5 (live)
    arm_window: 30  # samples of the arm-motion average range 1..500
    arm_offset: 0.5  # offset of the arm-motion term range 0..1 (live)
    arm_gain: 1.5  # gain of the arm-motion term [s/rad] range 0..20 (live)
    no_command_factor: 2  # arm term 0 after this many command durations without a command range 1..20 (live)
    signal_offset: 0.5  # offset of the divisor of the force signal range 0.01..5 (live)
    include_z: true  # the signal also takes the sensor's z force (along the hand, where pulls act in our handover pose); the thesis: x and y only (live)
  visual:
    hand_offset: [0.01, 0, -0.065]  # object relative to the tracked hand (x towards the robot, z up) [m] range -0.3..0.3 (live)
    distance: 0.04  # hand to handover frame distance that counts as near [m] range 0.005..0.3 (live)
    consecutive: 20  # tracker updates in a row that must be near range 1..200 (live)
    max_age: 0.5  # tracker data older than this is ignored [s] range 0.01..5 (live)
  load:
    enabled: true  # watch the carried load while giving (live)
    hand_mass: 0.55  # calibrated mass below the wrist F/T sensor (without the object) [kg] range 0..5 (live)
    threshold: 1  # lasting wrist force change (weight taken, pull) that triggers the release [N] range 0.05..20 (live)
    hold_time: 0.2  # the change must last this long [s] range 0..5 (live)
    reference_time: 0.3  # quiet samples after arming that estimate the sensor offset [s] range 0.01..5 (live)
    time_constant: 0.05  # low-pass of the force change and the wrist acceleration [s] range 0.001..1 (live)
    max_acceleration: 1.5  # the change does not count while the wrist accelerates more than this [m/s^2] range 0.01..20 (live)
  grasp:
    receive_stiffness: 0.5  # finger stiffness when receiving range 0.05..1 (live)
    verify_effort: 0.2  # finger resistance that verifies the grasp [Nm] range 0.001..2 (live)
    verify_timeout: 3.5  # closing without resistance this long means no object [s] range 0.5..20 (live)
    release_time: 1  # time for the giver's hand to open [s] range 0.1..10 (live)
gaze:
  rate: 100  # gaze and head control rate [Hz] range 10..1000
  pattern:
    main:
      mean: 1.4  # mean of the gaze duration Gaussian (before clamping) [s] range 0.05..10 (live)
      sd: 1.3  # standard deviation of the gaze duration Gaussian [s] range 0..10 (live)
      min: 0.5  # shortest gaze [s] range 0.05..10 (live)
      max: 2.5  # longest gaze [s] range 0.05..20 (live)
    sub:
      mean: 0.77  # mean of the gaze duration Gaussian (before clamping) [s] range 0.05..10 (live)
      sd: 0.58  # standard deviation of the gaze duration Gaussian [s] range 0..10 (live)
      min: 0.27  # shortest gaze [s] range 0.05..10 (live)
      max: 1.27  # longest gaze [s] range 0.05..20 (live)
    transition: 0.5  # extra time per gaze for moving between targets [s] range 0..3 (live)
    glance_chance: 1  # probability that a glance interrupts after a main gaze range 0..1 (live)
    seed: 7  # seed of the gaze duration draws range 0..2147483647
    history: 32  # past gaze entries kept for the Scene range 1..1000
  relay:
    min_duration: 0.5  # a gaze is held at least this long before the relay switches [s] range 0..5 (live)
    stale_age: 0.5  # target positions older than this are dropped (neutral instead) [s] range 0.01..5 (live)
    neutral: [2, 0, 0.3]  # neutral gaze point in the head base frame (head joints at zero) [m] range -10..10 (live)
    search_yaw: 0.7  # yaw of the look-left / look-right points from the neutral point [rad] range 0..1.5 (live)
  head:
    eye_speed: 6  # eye speed limit (never above the URDF limit) [rad/s] range 0.1..20 (live)
    eye_acceleration: 60  # eye acceleration limit [rad/s^2] range 1..500 (live)
    neck_speed: 1.2  # neck speed limit (never above the URDF limit) [rad/s] range 0.05..10 (live)
    neck_acceleration: 5  # neck acceleration limit [rad/s^2] range 0.1..100 (live)
    neck_share: 1  # part of the gaze angle the neck takes once settled (the eyes keep the rest) range 0..1 (live)
    neck_deadband: 0.08  # gaze shifts smaller than this move only the eyes [rad] range 0..0.5 (live)
    lid_gain: 1  # lid angle per eye tilt angle range 0..1.3 (live)
    lid_offset: 0  # lid angle at zero eye tilt [rad] range -0.8..0.8 (live)
    command_horizon: 0.05  # time_from_start of the head commands [s] range 0.01..0.5 (live)
    resync_error: 0.3  # measured head this far from the reference restarts the reference there [rad] range 0.01..3 (live)
    limit_margin: 0.02  # goals stay this far inside the URDF position limits (servo overshoot never hits a stop) [rad] range 0..0.2 (live)
gesture:
  second_arm:
    kind: "c_low"  # second-arm gesture taken at the start of a handover (one of: c_low c_high none) (live)
    rate: 100  # gesture cycles per second [Hz] range 10..1000
    command_duration: 0.25  # time_from_start of each gesture command [s] range 0.02..2 (live)
    low_offset: 0.15  # free hand this far below the object centre when presenting [m] range 0..0.5 (live)
    high_offset: 0.16  # free hand this far above the object centre when protecting (c_high) [m] range 0..0.5 (live)
    pass_offset: [0, 0.2, 0]  # via point beside the object (arm root frame) when the hand crosses its height [m] range -0.5..0.5 (live)
    pass_tolerance: 0.05  # the via point counts as passed this close [m] range 0.005..0.3 (live)
    pass_timeout: 2.5  # go on to the goal after this long heading for the via point [s] range 0.1..20 (live)
    protect_hold: 0.6  # c_high protects this long above the object before presenting [s] range 0..10 (live)
    protect_timeout: 3.5  # c_high presents at the latest this long after the start [s] range 0.1..30 (live)
    arrive_tolerance: 0.04  # a gesture target counts as reached this close [m] range 0.005..0.3 (live)
    convergence_rate: 3  # share of the remaining distance to the goal posture closed per second [1/s] range 0.1..50 (live)
    damping: 0.1  # lambda of the damped least squares (eq 7.5) range 1e-04..2 (live)
    rotation_weight: 0.3  # weight of the palm direction against the hand position range 0..1 (live)
    palm_normal: [0, -1, 0]  # direction out of the free palm in its handover frame range -1..1
    elbow_bend: 1.2  # elbow flexion of the bent-elbow IK seeds of the goal posture [rad] range 0..2.3 (live)
    ik_iterations: 60  # IK iterations per seed when a new target gets its goal posture range 1..5000 (live)
    ik_refine: 2  # IK iterations per cycle that follow a moving target range 0..100 (live)
    clearance: 0.01  # the free arm is pushed away from the robot and the object below this distance [m] range 0..0.3 (live)
    influence: 0.06  # below this distance the free arm's approach is slowed (velocity damper) [m] range 0..0.5 (live)
    clearance_gain: 4  # the gap to the closest part may shrink at gain * (gap - clearance) [1/s] range 0..50 (live)
    speed_fraction: 0.7  # joint speed clamp of the gesture as a share of each joint's URDF limit range 0.01..1 (live)
    max_acceleration: 2  # joint acceleration limit of the gesture reference [rad/s^2] range 0.05..50 (live)
    neutral_tolerance: 0.01  # the free arm is neutral when every joint is this close [rad] range 1e-04..0.2 (live)
  grabbing:
    open_at: 0  # reach progress at which the receiving hand opens range 0..1 (live)
    grab_at: 0.3  # reach progress at which the grab in the air starts range 0..1 (live)
    ready_at: 0.9  # reach progress from which the hand is held open, ready to close range 0..1 (live)
    grabs: 1  # small grabs in the air range 0..5 (live)
    grab_closure: 0.2  # share of the full hand closure of each grab range 0.01..0.8 (live)
    grab_hold: 0.15  # a grab holds its closure this long before reopening [s] range 0..2 (live)
    grab_pause: 0.2  # open pause between two grabs [s] range 0..2 (live)
    hand_time: 2.4  # the hand's full open-to-closed time at the gesture's finger stiffness [s] range 0.2..10
    stiffness: 1  # finger stiffness of the grabbing gesture range 0.05..1 (live)
  readiness:
    shoulder_lift: 0.12  # shoulder flexion added at the top of the readiness motion [rad] range -0.5..0.5 (live)
    elbow_lift: 0.3  # elbow flexion added at the top of the readiness motion [rad] range -0.8..0.8 (live)
    duration: 1.8  # duration of the readiness motion, up and back [s] range 0.2..10 (live)
    joint_speed_limit: 0.5  # peak joint speed of the readiness motion (never above the URDF limit) [rad/s] range 0.01..3 (live)
    check_step: 0.02  # joint-space spacing of the readiness motion's collision check [rad] range 0.001..0.2 (live)
behavior:
  initiative: "human"  # who starts the reach (human: react to the onset; robot: proactive) (one of: human robot) (live)
  approach_distance: 3  # a person this near starts the approach (social space) [m] range 0.5..10 (live)
  leave_distance: 3.5  # a person beyond this has left [m] range 0.5..12 (live)
  lost_timeout: 2  # no person track this long: the person has left [s] range 0.1..60 (live)
  onset_timeout: 30  # waiting for the person to reach out, then idle [s] range 1..600 (live)
  reach_timeout: 20  # reach and adapt without a transfer this long: retreat [s] range 1..600 (live)
  transfer_timeout: 8  # a transfer that neither releases nor verifies: retreat [s] range 1..120 (live)
  max_regrasps: 5  # empty closings before the robot gives up and retreats range 0..100 (live)
  retreat_timeout: 5  # a retreat not arrived this long after its planned end: hold (stuck) [s] range 1..120 (live)
  ready_tolerance: 0.05  # every arm joint this close to the ready pose: retreat done [rad] range 0.001..0.5 (live)
  torso_yaw_limit: 0.75  # torso turn towards the person, at most [rad] range 0..2 (live)
  torso_pitch_min: -0.1  # torso tilt, lowest [rad] range -0.3..0.3 (live)
  torso_pitch_max: 0.07  # torso tilt, highest [rad] range -0.3..0.3 (live)
  torso_pitch_gain: 0.25  # torso tilt per metre of face height below the reference [rad/m] range 0..2 (live)
  face_reference_height: 1.6  # face height that needs no torso tilt [m] range 0.5..2.5 (live)
  chest_below_face: 0.35  # the gaze's chest target: this far below the face (below face_reference_height while no face is seen) [m] range 0..1 (live)
  torso_rate: 10  # torso orientation commands while approaching [Hz] range 0.5..100 (live)
ros:
  topics:
    joint_states: "/joint_states"  # joint states in (sensor_msgs/JointState)
    wrench_right: "/meka_ros_pub/m3loadx6_ma29_lo/wrench"  # right wrist F/T sensor (geometry_msgs/WrenchStamped)
    wrench_left: "/meka_ros_pub/m3loadx6_ma30_lo/wrench"  # left wrist F/T sensor (geometry_msgs/WrenchStamped)
    depth_points: "/xtion/depth_registered/points"  # organised depth cloud of the hand camera (sensor_msgs/PointCloud2)
    depth_info: "/xtion/depth_registered/camera_info"  # intrinsics of the hand camera (sensor_msgs/CameraInfo)
    tf: "/tf"  # transforms; the hand camera's pose in the base frame at capture (tf2_msgs/TFMessage)
    camera_pose: "/hand_over/camera_pose"  # recordings: the hand camera's pose at capture bit for bit, a 3x4 matrix table (sensor_msgs/PointCloud2)
    skeletons: "/openpose/keypoints"  # body keypoints, one table cloud per person (sensor_msgs/PointCloud2)
    faces: "/openface2/faces"  # faces with gaze directions as a table cloud (sensor_msgs/PointCloud2)
    people: "/people_tracker/positions"  # laser person tracks as a table cloud (sensor_msgs/PointCloud2)
    operator_input: "/hand_over/operator"  # the operator's remote: buttons start, e-stop, release (sensor_msgs/Joy)
    carried_object: "/hand_over/carried_object"  # pose of the object while the robot holds it (geometry_msgs/PoseStamped)
    trajectory_command: "/meka_roscontrol/{controller}_position_trajectory_controller/command"  # joint trajectory controller command topic; {controller} is replaced (trajectory_msgs/JointTrajectory)
    hand_command: "/hand_over/hand_command"  # hand open/close/stop with stiffness (std_msgs/String, JSON)
    emergency_stop: "/hand_over/emergency_stop"  # emergency stop and its release (std_msgs/Bool)
    session: "/hand_over/session"  # a recording's header: source, seed, joint names, time origin (std_msgs/String, JSON)
    arm_stiffness: "/hand_over/arm_stiffness"  # stiffness of both arms, 0..1 (std_msgs/Float64)
    phase: "/hand_over/phase"  # phase transitions with time and cause (std_msgs/String, JSON)
    otp_static: "/otpprediction/static"  # static OTP (geometry_msgs/PointStamped)
    otp_dynamic: "/otpprediction/dynamic"  # dynamic OTP (geometry_msgs/PointStamped)
    otp_integrated: "/otpprediction/integrated"  # integrated OTP (geometry_msgs/PointStamped)
    hand_track: "/hand_over/hand_track"  # tracked hand position (geometry_msgs/PointStamped)
    gaze_target: "/gaze_relay/target_point"  # the gaze relay's target (geometry_msgs/PointStamped)
    params: "/hand_over/params"  # parameter revisions (std_msgs/String: JSON with the YAML)
    sim_object: "/simulator/object"  # simulator truth: the object's pose (geometry_msgs/PoseStamped)
    sim_events: "/simulator/events"  # simulator truth: what the simulated person did, who holds the object (std_msgs/String, JSON)
  stale_timeout: 0.2  # live robot: inputs older than this stop the robot safely (hold, keep the grasp) [s] range 0.01..5
  connect_timeout: 5  # live robot: how long to wait for the ROS master [s] range 0.1..120
  hold_time: 0.25  # live robot: a safe stop's hold trajectory reaches the last known positions in this [s] range 0.01..2
  node_name: "handover_studio"  # live robot: the ROS node name
