// Python bindings: cameras, extrinsics, depth PNGs and ObstaclePerception.process on NumPy
// depth images (float32 metres, viewed in place, never copied).
#include <cmath>

#include "common.hpp"
#include "setik/camera.hpp"
#include "setik/perception/camera_info.hpp"
#include "setik/perception/depth_image.hpp"
#include "setik/perception/extrinsics.hpp"
#include "setik/perception/obstacle_perception.hpp"

namespace setik::python {

namespace {

// A NumPy array that owns a heap Image<T> (moved in, no copy): shape (height, width).
template <class T>
py::array_t<T> imageArray(Image<T>&& image) {
  auto* owned = new Image<T>(std::move(image));
  py::capsule free(owned, [](void* p) { delete static_cast<Image<T>*>(p); });
  return py::array_t<T>({owned->height, owned->width}, owned->data.data(), free);
}

// Read-only (height, width) view of an image owned by `owner`.
template <class T>
py::array imageView(const Image<T>& image, py::handle owner) {
  py::array a(py::dtype::of<T>(), {image.height, image.width}, image.data.data(), owner);
  makeReadOnly(a);
  return a;
}

// The depth argument: float32 metres, C-contiguous, shape (height, width) of the camera.
DepthView depthArg(py::handle value, const CameraModel& camera, const std::string& source) {
  const std::string field = "depth";
  if (!py::isinstance<py::array>(value))
    throw Error(source, field, "expected a NumPy float32 array (height, width) in metres, got " +
                                   std::string(py::str(value.get_type().attr("__name__"))));
  const auto a = py::reinterpret_borrow<py::array>(value);
  if (!py::isinstance<py::array_t<float>>(a)) {  // native float32 (any equivalent dtype)
    std::string hint;
    if (py::isinstance<py::array_t<std::uint16_t>>(a))
      hint = " (millimetres? convert with depth.astype(numpy.float32) * 0.001)";
    else if (py::isinstance<py::array_t<double>>(a))
      hint = " (convert with depth.astype(numpy.float32))";
    throw Error(source, field, "has dtype " + std::string(py::str(a.dtype())) + ", expected float32 metres" + hint);
  }
  if (a.ndim() != 2)
    throw Error(source, field, "must be 2-D (height, width), got " + std::to_string(a.ndim()) + " dimensions");
  const std::string expected = "(" + std::to_string(camera.height()) + ", " + std::to_string(camera.width()) + ")";
  if (a.shape(0) != camera.height() || a.shape(1) != camera.width())
    throw Error(source, field,
                "has shape (" + std::to_string(a.shape(0)) + ", " + std::to_string(a.shape(1)) + "), the camera is " +
                    expected + " (height, width)");
  if (!(a.flags() & py::array::c_style))
    throw Error(source, field, "must be C-contiguous (numpy.ascontiguousarray(depth)); it is a strided view");
  return DepthView(static_cast<const float*>(a.data()), camera.width(), camera.height());
}

DepthImage depthImageCopy(py::handle value, const std::string& source) {
  if (!py::isinstance<py::array>(value)) throw Error(source, "depth", "expected a NumPy float32 array (height, width)");
  const auto a = py::reinterpret_borrow<py::array>(value);
  if (!py::isinstance<py::array_t<float>>(a) || a.ndim() != 2)
    throw Error(source, "depth", "expected a 2-D float32 array in metres, got dtype " + std::string(py::str(a.dtype())) +
                                     " with " + std::to_string(a.ndim()) + " dimensions");
  const auto c = py::array_t<float, py::array::c_style>::ensure(a);
  DepthImage img(static_cast<int>(c.shape(1)), static_cast<int>(c.shape(0)));
  std::copy(c.data(), c.data() + c.size(), img.data.begin());
  return img;
}

void bindCamera(py::module_& m) {
  py::class_<CameraModel>(m, "CameraModel", R"doc(
A pinhole camera with optional Brown–Conrady distortion. Frame C: x right, y down, z along the
optical axis; pixel (u, v) = (column, row), integer coordinates at pixel centres.)doc")
      .def(py::init<int, int, double, double, double, double, std::vector<double>, std::string>(), py::arg("width"),
           py::arg("height"), py::arg("fx"), py::arg("fy"), py::arg("cx"), py::arg("cy"),
           py::arg("distortion") = std::vector<double>{}, py::arg("source") = "<camera>",
           "Intrinsics in pixels; distortion: OpenCV order k1, k2, p1, p2[, k3[, k4, k5, k6]] (0, 4, 5 or 8\n"
           "values). Raises setik.Error for non-finite values, fx/fy <= 0, a bad size or coefficient count.")
      .def_property_readonly("width", &CameraModel::width, "[px]")
      .def_property_readonly("height", &CameraModel::height, "[px]")
      .def_property_readonly("fx", &CameraModel::fx, "[px]")
      .def_property_readonly("fy", &CameraModel::fy, "[px]")
      .def_property_readonly("cx", &CameraModel::cx, "[px]")
      .def_property_readonly("cy", &CameraModel::cy, "[px]")
      .def_property_readonly("distortion", &CameraModel::distortion, "Coefficients as given.")
      .def_property_readonly("has_distortion", &CameraModel::hasDistortion, "Any non-zero coefficient.")
      .def_property_readonly("source", &CameraModel::source, "Where it came from (errors).")
      .def(
          "project",
          [](const CameraModel& c, py::handle p_C) -> py::object {
            Eigen::Vector2d uv;
            if (!c.project(vec3Arg(p_C, "CameraModel.project", "p_C"), uv)) return py::none();
            return py::cast(uv);
          },
          py::arg("p_C"), "Pixel (u, v) of a point p_C [m, camera frame], with distortion; None when z <= 0.")
      .def(
          "backproject",
          [](const CameraModel& c, double u, double v, double depth_m) { return c.backproject(u, v, depth_m); },
          py::arg("u"), py::arg("v"), py::arg("depth_m"), "Point of (sub)pixel (u, v) at depth [m], camera frame.")
      .def(
          "__repr__", [](const CameraModel& c) {
            return "<CameraModel " + std::to_string(c.width()) + "x" + std::to_string(c.height()) + " from " + c.source() + ">";
          });

  m.def("load_camera_model", &loadCameraModel, py::arg("path"), py::arg("opencv_width") = 512,
        py::arg("opencv_height") = 424,
        "Intrinsics from a ROS camera_info YAML or an iai_kinect2 OpenCV calib_ir.yaml (whose image size\n"
        "is not in the file: opencv_width x opencv_height).");

  py::class_<Extrinsics>(m, "Extrinsics", "The pose X_parent_child of a child frame (a camera) in a parent frame (the base).")
      .def_readonly("parent_frame", &Extrinsics::parent_frame, "Parent frame name.")
      .def_readonly("child_frame", &Extrinsics::child_frame, "Child frame name.")
      .def_property_readonly(
          "X_parent_child", [](const Extrinsics& e) { return poseArray(e.X_parent_child); },
          "4x4 pose [m] of the child frame in the parent frame.");
  m.def("load_extrinsics", &loadExtrinsics, py::arg("path"),
        "Read an extrinsics YAML (translation [m] + rotation quaternion x, y, z, w or rpy [rad]).");
  m.def("parse_extrinsics", &parseExtrinsics, py::arg("yaml"), py::arg("source") = "<yaml>", "The same from text.");

  m.def(
      "load_depth_png",
      [](const std::string& path, const CameraModel* expected, double depth_shift_mm) {
        DepthLoadOptions o;
        o.depth_shift_mm = depth_shift_mm;
        return imageArray(loadDepthPng(path, expected, o));
      },
      py::arg("path"), py::arg("camera") = nullptr, py::arg("depth_shift_mm") = 0.0,
      "A 16-bit millimetre depth PNG as a float32 (height, width) array in metres (0 = no measurement).\n"
      "With `camera`, its size must be the camera's. Raises setik.Error naming the file.");
  m.def(
      "write_depth_png",
      [](const std::string& path, py::handle depth) { writeDepthPng(path, depthImageCopy(depth, "write_depth_png")); },
      py::arg("path"), py::arg("depth"),
      "Write float32 metres as a 16-bit millimetre PNG (rounded; <= 0, NaN and > 65.535 m become 0).");
}

void bindObstaclePerception(py::module_& m) {
  py::class_<SelfFilterOptions> sf(m, "SelfFilterOptions", "Self-filter: the robot's collision shapes inflated, then removed.");
  Fields<SelfFilterOptions>(sf).all().finish();
  py::class_<DepthDistanceOptions> dd(m, "DepthDistanceOptions", "Depth-space distances (Flacco et al. 2015).");
  Fields<DepthDistanceOptions>(dd).all().finish();
  py::class_<OutlierRejectionOptions> orj(
      m, "OutlierRejectionOptions",
      "Outlier rejection: a pixel needs min_neighbours of its window at a similar depth, else it is ignored.");
  Fields<OutlierRejectionOptions>(orj).all().finish();
  py::class_<ObstaclePerceptionOptions> po(m, "ObstaclePerceptionOptions", "Options of ObstaclePerception.");
  Fields<ObstaclePerceptionOptions>(po).all().finish();

  py::class_<PointDistance>(m, "PointDistance", "The closest obstacle point of one control point in one frame.")
      .def_readonly("found", &PointDistance::found, "An obstacle point within rho_m.")
      .def_readonly("distance_m", &PointDistance::distance_m, "‖O − P‖ [m] (inf when not found).")
      .def_readonly("p_C_obstacle", &PointDistance::p_C_obstacle, "O in the camera frame [m].")
      .def_readonly("p_B_obstacle", &PointDistance::p_B_obstacle, "O in the base frame [m].")
      .def_readonly("u", &PointDistance::u, "O's pixel column (-1: none).")
      .def_readonly("v", &PointDistance::v, "O's pixel row (-1: none).")
      .def_readonly("shadow", &PointDistance::shadow, "O is a shadow point (its pixel lies in front of P).")
      .def_readonly("camera", &PointDistance::camera, "Index of the camera that saw O.")
      .def_readonly("p_C_point", &PointDistance::p_C_point, "The control point P in the camera frame [m].")
      .def_readonly("point_projects", &PointDistance::point_projects, "P is in front of the camera and in the image.")
      .def_readonly("point_pixel", &PointDistance::point_pixel, "P's (sub)pixel (u, v).")
      .def_readonly("pixels_in_window", &PointDistance::pixels_in_window, "Pixels of the examined window.")
      .def_readonly("pixels_invalid", &PointDistance::pixels_invalid, "Of those, invalid (0, NaN, out of range).")
      .def_readonly("pixels_examined", &PointDistance::pixels_examined, "Valid pixels in the depth window.")
      .def_readonly("pixels_rejected", &PointDistance::pixels_rejected,
                    "Candidates ignored as unsupported outliers (only those that would have been nearest are tested).")
      .def_property_readonly("pixels_valid", &PointDistance::pixels_valid, "pixels_in_window − pixels_invalid.")
      .def("__repr__", [](const PointDistance& d) {
        return d.found ? "<PointDistance " + std::to_string(d.distance_m) + " m>" : std::string("<PointDistance not found>");
      });

  py::class_<ObstaclePerception>(m, "ObstaclePerception", R"doc(
One camera's per-frame pipeline: self-filter the depth frame at the robot's joint positions, then
the depth-space minimum distance of every control point (buffers sized once).

    perception = setik.ObstaclePerception(model, camera, X_BC)   # X_BC: 4x4 camera pose in B
    for d in perception.process(q, depth_m):                      # float32 (H, W) metres
        if d.found: print(d.distance_m, d.p_B_obstacle)

The depth array is read in place (no copy): it must be float32 metres, C-contiguous, shape
(camera.height, camera.width); anything else raises setik.Error.)doc")
      .def(py::init([](std::shared_ptr<RobotModel> model, const CameraModel& camera, py::handle X_BC,
                       std::optional<std::vector<ControlPoint>> points, const ObstaclePerceptionOptions& options,
                       int camera_index) {
             std::vector<ControlPoint> cps = points ? *points : paperControlPoints(*model);
             return std::make_unique<ObstaclePerception>(model, camera, poseArg(X_BC, "ObstaclePerception", "X_BC"),
                                                         std::move(cps), options, camera_index);
           }),
           py::arg("model"), py::arg("camera"), py::arg("X_BC"), py::arg("control_points") = py::none(),
           py::arg("options") = ObstaclePerceptionOptions{}, py::arg("camera_index") = 0,
           "X_BC: 4x4 pose of the camera (optical frame C) in the base frame B [m]; control_points:\n"
           "default paper_control_points(model).")
      .def(
          "process",
          [](ObstaclePerception& p, py::handle q, py::handle depth) {
            const std::string source = "ObstaclePerception.process";
            const DepthView view = depthArg(depth, p.camera(), source);
            const Eigen::VectorXd qv = vectorArg(q, source, "q", -1, true);  // size: checked by process()
            const auto r = p.process(qv, view);
            return std::vector<PointDistance>(r.begin(), r.end());
          },
          py::arg("q"), py::arg("depth"),
          "Filter `depth` (float32 metres, (height, width)) at joint positions q [rad|m], then evaluate\n"
          "every control point: a list of PointDistance (base and camera frames).")
      .def_property_readonly(
          "results",
          [](const ObstaclePerception& p) {
            const auto r = p.results();
            return std::vector<PointDistance>(r.begin(), r.end());
          },
          "The last process() results (copies).")
      .def_property_readonly(
          "filtered", [](py::object self) { return imageView(self.cast<const ObstaclePerception&>().filtered(), self); },
          "The last self-filtered depth frame [m], float32 (height, width), a read-only view.")
      .def_property_readonly(
          "mask", [](py::object self) { return imageView(self.cast<const ObstaclePerception&>().mask(), self); },
          "The last robot mask (255 = robot pixel), uint8 (height, width), a read-only view.")
      .def_property_readonly("control_points", &ObstaclePerception::controlPoints, "The ControlPoints.")
      .def_property_readonly("camera", &ObstaclePerception::camera, "The CameraModel.")
      .def_property_readonly(
          "camera_pose", [](const ObstaclePerception& p) { return poseArray(p.cameraPose()); }, "X_BC, 4x4 [m].")
      .def(
          "set_camera_pose",
          [](ObstaclePerception& p, py::handle X_BC) {
            p.setCameraPose(poseArg(X_BC, "ObstaclePerception.set_camera_pose", "X_BC"));
          },
          py::arg("X_BC"), "Move the camera: 4x4 pose in the base frame [m].")
      .def_property_readonly("filter_ms", &ObstaclePerception::filterMs, "Wall time of the last self-filter [ms].")
      .def_property_readonly("distance_ms", &ObstaclePerception::distanceMs, "Wall time of the last distances [ms].");
}

}  // namespace

void bindPerception(py::module_& m) {
  bindCamera(m);
  bindObstaclePerception(m);
}

}  // namespace setik::python
