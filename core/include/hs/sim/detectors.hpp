// The simulated skeleton/face detector (2D + 3D keypoints with noise, ~18 Hz, 0.3-0.4 s latency) and
// the laser person tracker (position on the floor, ~10 Hz).
#pragma once

#include "hs/common/rng.hpp"
#include "hs/common/sensors.hpp"
#include "hs/params/sim.hpp"
#include "hs/sim/depth_camera.hpp"
#include "hs/sim/human.hpp"

#include <optional>

namespace hs {

/// Keypoints of `body` as the detector sees them from the camera at `camera_pose` (optical frame
/// in the base frame); nothing when the person is out of view, too far or not facing the camera.
std::optional<SkeletonDetection> detect_skeleton(const HumanBody& body, const Iso3& camera_pose,
                                                 const std::string& frame, const DepthCamera& intrinsics,
                                                 const SimDetectorParams& params, Rng& rng, Seconds stamp,
                                                 Seconds arrival);
/// The face of `body` in the base frame, when the camera at `camera_pose` can see it.
std::optional<FaceDetection> detect_face(const HumanBody& body, const Iso3& camera_pose, const DepthCamera& intrinsics,
                                         const SimDetectorParams& params, Rng& rng, Seconds stamp, Seconds arrival);
/// The laser tracker's estimate of the person's floor position (and velocity from `previous`).
std::optional<PersonTrack> track_person(const HumanBody& body, const std::optional<PersonTrack>& previous,
                                        const SimDetectorParams& params, Rng& rng, Seconds stamp);

}  // namespace hs
