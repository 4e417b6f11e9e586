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
  double rho_m = 0.5;
  // The self-filter pads the arm's collision geometry by 3 cm: the Kinect v2's noise and the
  // calibration error put the arm's own surface in front of its model by about that much.
  SelfFilterOptions self_filter{.scale = 1.0, .padding_m = 0.03, .tolerance_m = 0.05};
  OutlierRejectionOptions outliers;
  // Without `box`, the occlusion map's box is raised above the highest horizontal scene plane
  // below the arm (the floor).
  OcclusionMapOptions occlusion;
  bool occlusion_box_given = false;

  static constexpr auto fields() {
    using C = PerceptionSpec;
    return std::tuple{
        Field{"rho_m", &C::rho_m, "half side of the region of surveillance [m]"},
        Field{"self_filter", &C::self_filter, "the robot's own pixels removed (SelfFilterOptions)"},
        Field{"outliers", &C::outliers, "unsupported pixels ignored (OutlierRejectionOptions)"},
        Field{"occlusion", &C::occlusion,
              "the occlusion map: unseen space, fused over the cameras, remembered at human speed, "
              "treated as an obstacle (OcclusionMapOptions)"},
    };
  }
};

// The options of a library DepthCameraSensor for these settings: self-filter and distances
// from `perception`, unknown space from `unknown_space`, depths outside the camera's range
// (min_valid_depth_m, max_valid_depth_m] invalid (a Kinect v2: 0.5 to 4.5 m).
DepthCameraSensorOptions depthSensorOptions(const PerceptionSpec& perception, const UnknownSpaceOptions& unknown_space,
                                            double min_valid_depth_m, double max_valid_depth_m);

}  // namespace setik
