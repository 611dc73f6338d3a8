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
object:
  length: 0.18  # object length [m] range 0.02..0.6
  radius: 0.025  # object radius [m] range 0.005..0.15
  mass: 0.2  # object mass [kg] range 0..3
