# A headset camera for `handover-studio anchor detect|check` (mr_bridge/include/hs/mr/anchor.hpp
# lists every key). Replace with the intrinsics of your headset's camera (its SDK or a calibration):
# pinhole focal lengths and principal point in pixels at the image size below, OpenCV distortion.
width: 1280
height: 720
fx: 1000
fy: 1000
cx: 639.5
cy: 359.5
k1: 0
k2: 0
p1: 0
p2: 0
k3: 0
# The axes of the camera pose the headset reports with each image (--camera-pose): opencv (x right,
# y down, z forward) or gl (x right, y up, looking along -z: WebXR, three.js).
pose_convention: gl
