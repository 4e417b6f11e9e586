#pragma once
// PerceptionSpec — the `perception:` section of a configuration: the self-filter, the region
// of surveillance, outlier rejection and the occlusion map, as the simulator and the live
// perception (LivePerception) both run them.
#include "setik/fields.hpp"
#include "setik/perception/depth_camera_sensor.hpp"
#include "setik/perception/occlusion_map.hpp"
#include "setik/perception/outlier_rejection.hpp"
#include "setik/perception/unknown_space.hpp"

namespace setik {

// Perception settings (self-filter of the robot's collision geometry, depth-space distances).
struct PerceptionSpec {
  #include "setik/online/fields/PerceptionSpec.inc"  // members and fields() from schema/online/perception_spec.yaml
  bool occlusion_box_given = false;
};

// The options of a library DepthCameraSensor for these settings: self-filter and distances
// from `perception`, unknown space from `unknown_space`, depths outside the camera's range
// (min_valid_depth_m, max_valid_depth_m] invalid (a Kinect v2: 0.5 to 4.5 m).
DepthCameraSensorOptions depthSensorOptions(const PerceptionSpec& perception, const UnknownSpaceOptions& unknown_space,
                                            double min_valid_depth_m, double max_valid_depth_m);

}  // namespace setik
