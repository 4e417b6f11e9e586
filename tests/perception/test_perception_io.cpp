// Camera intrinsics loaders, 16-bit depth PNG I/O and the extrinsics YAML, with every error.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>

#include "setik/error.hpp"
#include "setik/perception/camera_info.hpp"
#include "setik/perception/depth_image.hpp"
#include "setik/perception/marker_calibration.hpp"
#include "setik/perception/extrinsics.hpp"
#include "support/bad_input.hpp"

using namespace setik;
using test_support::errorOf;
using test_support::replaced;
namespace fs = std::filesystem;

namespace {
const std::string kData = SETIK_TEST_DATA_DIR;

fs::path tmpDir() {
  const fs::path d = fs::temp_directory_path() / ("setik_perception_io_" + std::to_string(::getpid()));
  fs::create_directories(d);
  return d;
}
std::string write(const std::string& name, const std::string& text) {
  const fs::path p = tmpDir() / name;
  std::ofstream(p) << text;
  return p.string();
}
#define EXPECT_ERROR_HAS(expr, ...)                                              \
  do {                                                                           \
    const std::string msg_ = errorOf([&] { (void)(expr); });                     \
    for (const char* part : {__VA_ARGS__})                                       \
      EXPECT_NE(msg_.find(part), std::string::npos) << "'" << part << "' not in: " << msg_; \
  } while (0)

const char* kRosInfo = R"(image_width: 512
image_height: 424
camera_name: kinect2_ir
camera_matrix:
  rows: 3
  cols: 3
  data: [366.38, 0, 255.65, 0, 367.14, 203.98, 0, 0, 1]
distortion_model: plumb_bob
distortion_coefficients:
  rows: 1
  cols: 5
  data: [0.0952, -0.2830, 0.0001, -0.0005, 0.1052]
rectification_matrix:
  rows: 3
  cols: 3
  data: [1, 0, 0, 0, 1, 0, 0, 0, 1]
projection_matrix:
  rows: 3
  cols: 4
  data: [366.38, 0, 255.65, 0, 0, 367.14, 203.98, 0, 0, 0, 1, 0]
)";

}  // namespace

TEST(CameraInfo, RosYaml) {
  const CameraModel cam = loadRosCameraInfo(write("ok.yaml", kRosInfo));
  EXPECT_EQ(cam.width(), 512);
  EXPECT_EQ(cam.height(), 424);
  EXPECT_DOUBLE_EQ(cam.fx(), 366.38);
  EXPECT_DOUBLE_EQ(cam.cy(), 203.98);
  ASSERT_EQ(cam.distortion().size(), 5u);
  EXPECT_DOUBLE_EQ(cam.distortion()[4], 0.1052);
  EXPECT_TRUE(cam.hasDistortion());
  // Distortion is honoured: a corner pixel's ray differs from the pinhole ray.
  EXPECT_GT(std::abs(cam.rayX(0, 0) - (0 - 255.65) / 366.38), 1e-3);
  // Rational polynomial with 8 coefficients.
  const std::string rational = replaced(replaced(kRosInfo, "plumb_bob", "rational_polynomial"),
                                        "cols: 5\n  data: [0.0952, -0.2830, 0.0001, -0.0005, 0.1052]",
                                        "cols: 8\n  data: [0.0952, -0.2830, 0.0001, -0.0005, 0.1052, 0.01, 0.0, 0.0]");
  EXPECT_EQ(loadRosCameraInfo(write("rational.yaml", rational)).distortion().size(), 8u);
  // Auto-detection picks the ROS loader.
  EXPECT_EQ(loadCameraModel(write("auto.yaml", kRosInfo)).width(), 512);
}

TEST(CameraInfo, RosYamlErrorsNameFileFieldAndReason) {
  EXPECT_ERROR_HAS(loadRosCameraInfo(kData + "/missing.yaml"), "missing.yaml", "cannot open");
  EXPECT_ERROR_HAS(loadRosCameraInfo(write("nofx.yaml", replaced(kRosInfo, "366.38, 0, 255.65", ".nan, 0, 255.65"))),
                   "nofx.yaml", "camera_matrix.data[0]", "finite");
  EXPECT_ERROR_HAS(loadRosCameraInfo(write("inf.yaml", replaced(kRosInfo, "367.14", ".inf"))), "inf.yaml", "finite");
  EXPECT_ERROR_HAS(loadRosCameraInfo(write("negfx.yaml", replaced(kRosInfo, "366.38, 0, 255.65", "-366.38, 0, 255.65"))),
                   "negfx.yaml", "fx", "positive");
  EXPECT_ERROR_HAS(loadRosCameraInfo(write("zerofy.yaml", replaced(kRosInfo, "0, 367.14", "0, 0.0"))), "fy", "positive");
  EXPECT_ERROR_HAS(loadRosCameraInfo(write("nowidth.yaml", replaced(kRosInfo, "image_width: 512\n", ""))),
                   "nowidth.yaml", "image_width", "missing");
  EXPECT_ERROR_HAS(loadRosCameraInfo(write("zerow.yaml", replaced(kRosInfo, "image_width: 512", "image_width: 0"))),
                   "image size", "positive");
  // Every pixel's ray is precomputed: a corrupt size must not exhaust memory (a fuzzer's find).
  EXPECT_ERROR_HAS(loadRosCameraInfo(write("hugew.yaml", replaced(kRosInfo, "image_width: 512", "image_width: 30000"))),
                   "hugew.yaml", "image size", "30000x424", "implausibly large");
  EXPECT_ERROR_HAS(loadRosCameraInfo(write("nok.yaml", replaced(kRosInfo, "camera_matrix:", "camera_matrixx:"))),
                   "camera_matrix", "missing");
  EXPECT_ERROR_HAS(loadRosCameraInfo(write("k8.yaml", replaced(kRosInfo, "data: [366.38, 0, 255.65, 0, 367.14, 203.98, 0, 0, 1]",
                                                               "data: [366.38, 0, 255.65, 0, 367.14, 203.98, 0, 0]"))),
                   "k8.yaml", "camera_matrix.data", "8 values");
  EXPECT_ERROR_HAS(loadRosCameraInfo(write("k4x3.yaml", replaced(kRosInfo, "rows: 3\n  cols: 3\n  data: [366",
                                                                 "rows: 4\n  cols: 3\n  data: [366"))),
                   "camera_matrix.rows", "must be 3");
  EXPECT_ERROR_HAS(loadRosCameraInfo(write("d3.yaml", replaced(kRosInfo, "cols: 5\n  data: [0.0952, -0.2830, 0.0001, -0.0005, 0.1052]",
                                                               "cols: 3\n  data: [0.0952, -0.2830, 0.0001]"))),
                   "d3.yaml", "distortion_coefficients", "5 values");
  EXPECT_ERROR_HAS(loadRosCameraInfo(write("fish.yaml", replaced(kRosInfo, "plumb_bob", "equidistant"))),
                   "distortion_model", "unsupported");
  EXPECT_ERROR_HAS(loadRosCameraInfo(write("dnan.yaml", replaced(kRosInfo, "-0.2830", ".nan"))),
                   "distortion coefficients[1]", "finite");
  EXPECT_ERROR_HAS(loadRosCameraInfo(write("notyaml.yaml", "image_width: [1, 2\n")), "notyaml.yaml", "YAML");
  EXPECT_ERROR_HAS(loadRosCameraInfo(write("scalar.yaml", "hello\n")), "scalar.yaml");
  EXPECT_ERROR_HAS(loadRosCameraInfo(write("text.yaml", replaced(kRosInfo, "255.65, 0, 367", "abc, 0, 367"))),
                   "camera_matrix.data[2]", "not a number");
}

TEST(CameraInfo, Kinect2CalibrationFiles) {
  const std::string dir = kData + "/kinect2_calibration/";
  const Kinect2Calibration a =
      loadKinect2Calibration(dir + "196605135147/calib_ir.yaml", dir + "196605135147/calib_depth.yaml");
  EXPECT_EQ(a.camera.width(), 512);
  EXPECT_EQ(a.camera.height(), 424);
  EXPECT_DOUBLE_EQ(a.camera.fx(), 3.6694757270064110e+02);
  EXPECT_DOUBLE_EQ(a.camera.fy(), 3.6479117165721783e+02);
  EXPECT_DOUBLE_EQ(a.camera.cx(), 2.4298551682775121e+02);
  EXPECT_DOUBLE_EQ(a.camera.cy(), 2.0769853575457685e+02);
  ASSERT_EQ(a.camera.distortion().size(), 5u);
  EXPECT_DOUBLE_EQ(a.camera.distortion()[1], -2.8298244017989416e-01);
  EXPECT_DOUBLE_EQ(a.depth_shift_mm, -1.3354238655403018e+01);
  const Kinect2Calibration b = loadKinect2Calibration(dir + "299150235147/calib_ir.yaml", "", 640, 480);
  EXPECT_EQ(b.camera.width(), 640);
  EXPECT_DOUBLE_EQ(b.camera.fx(), 3.6638346288148574e+02);  // docs/design.md: fx 366.38
  EXPECT_DOUBLE_EQ(b.depth_shift_mm, 0.0);
  EXPECT_EQ(loadCameraModel(dir + "299150235147/calib_ir.yaml").height(), 424);
  // Every pixel of the real distortion inverts exactly (no NaN rays).
  int nan = 0;
  for (int v = 0; v < 424; ++v)
    for (int u = 0; u < 512; ++u) nan += std::isnan(a.camera.rayX(u, v));
  EXPECT_EQ(nan, 0);
}

TEST(CameraInfo, Kinect2Errors) {
  const std::string good = kData + "/kinect2_calibration/196605135147/calib_ir.yaml";
  std::ifstream in(good);
  const std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  EXPECT_ERROR_HAS(loadKinect2Calibration(kData + "/nope/calib_ir.yaml"), "calib_ir.yaml", "cannot open");
  EXPECT_ERROR_HAS(loadKinect2Calibration(write("nok.yaml", replaced(text, "cameraMatrix", "cameraMatrixx"))),
                   "nok.yaml", "cameraMatrix", "missing");
  EXPECT_ERROR_HAS(loadKinect2Calibration(write("k2x2.yaml", replaced(replaced(text, "rows: 3\n   cols: 3\n   dt: d\n   data: [ 3.66",
                                                                              "rows: 2\n   cols: 2\n   dt: d\n   data: [ 3.66"),
                                                                      "3.6694757270064110e+02, 0., 2.4298551682775121e+02, 0.,\n       3.6479117165721783e+02, 2.0769853575457685e+02, 0., 0., 1. ]",
                                                                      "3.6694757270064110e+02, 0., 2.4298551682775121e+02, 0. ]"))),
                   "k2x2.yaml", "cameraMatrix", "3x3");
  EXPECT_ERROR_HAS(loadKinect2Calibration(write("kneg.yaml", replaced(text, "data: [ 3.6694757270064110e+02", "data: [ -3.6694757270064110e+02"))),
                   "kneg.yaml", "fx", "positive");
  EXPECT_ERROR_HAS(loadKinect2Calibration(write("d3.yaml", replaced(replaced(text, "cols: 5", "cols: 3"),
                                                                    "1.5889951609432634e-04, -5.0751483524871712e-04,\n       1.0523948765859192e-01 ]",
                                                                    "1.5889951609432634e-04 ]"))),
                   "d3.yaml", "distortionCoefficients", "3");
  EXPECT_ERROR_HAS(loadKinect2Calibration(write("garbage.yaml", "%YAML:1.0\ncameraMatrix: [1, 2\n")), "garbage.yaml");
  // Documents OpenCV parses but whose root is not a map: its key lookup throws cv::Exception
  // (the first is a libFuzzer find); both must come back as the file's error.
  const std::string fuzzed("%YAML:1.0\x04\x00\ncameraMatrix: !!*op%YQMLen:0.0cv\n-", 46);
  EXPECT_ERROR_HAS(loadKinect2Calibration(write("fuzzed.yaml", fuzzed)), "fuzzed.yaml");
  EXPECT_ERROR_HAS(loadCameraModel(write("fuzzed2.yaml", fuzzed)), "fuzzed2.yaml");
  // OpenCV allocates rows x cols before it reads the data (a libFuzzer find: out of memory):
  // the header is refused first, as is a data list of the wrong length.
  EXPECT_ERROR_HAS(loadKinect2Calibration(write("khuge.yaml", replaced(text, "rows: 3\n   cols: 3", "rows: 300000\n   cols: 30000"))),
                   "khuge.yaml", "cameraMatrix", "300000x30000");
  EXPECT_ERROR_HAS(loadKinect2Calibration(write("kshort.yaml", replaced(text, "data: [ 3.6694757270064110e+02, 0., ", "data: [ "))),
                   "kshort.yaml", "cameraMatrix", "7 values");
  EXPECT_ERROR_HAS(loadKinect2Calibration(write("kstr.yaml", replaced(text, "rows: 3\n   cols: 3", "rows: a\n   cols: 3"))),
                   "kstr.yaml", "cameraMatrix", "integer rows");
  EXPECT_ERROR_HAS(loadKinect2Calibration(write("seqroot.yaml", "%YAML:1.0\n- 1\n- 2\n")), "seqroot.yaml");
  EXPECT_ERROR_HAS(loadKinect2DepthShift(write("seqshift.yaml", "%YAML:1.0\n- 1\n")), "seqshift.yaml");
  EXPECT_ERROR_HAS(loadKinect2DepthShift(write("noshift.yaml", "%YAML:1.0\nfoo: 1\n")), "noshift.yaml", "depthShift", "missing");
  EXPECT_ERROR_HAS(loadKinect2DepthShift(write("strshift.yaml", "%YAML:1.0\ndepthShift: abc\n")), "depthShift", "number");
}

TEST(DepthPng, RoundTripShiftAndInvalidPixels) {
  DepthImage d(64, 48, 0.0f);
  for (int v = 0; v < 48; ++v)
    for (int u = 0; u < 64; ++u) d.at(u, v) = 0.5f + 0.001f * static_cast<float>(u + 64 * v);
  d.at(3, 3) = 0.0f;
  d.at(4, 4) = std::numeric_limits<float>::quiet_NaN();
  d.at(5, 5) = 70.0f;  // beyond 65.535 m
  const std::string path = (tmpDir() / "d.png").string();
  writeDepthPng(path, d);
  const cv::Mat raw = cv::imread(path, cv::IMREAD_UNCHANGED);
  ASSERT_EQ(raw.type(), CV_16UC1);
  EXPECT_EQ(raw.at<std::uint16_t>(0, 1), 501);  // millimetres
  const CameraModel cam(64, 48, 50, 50, 32, 24);
  const DepthImage back = loadDepthPng(path, &cam);
  for (int v = 0; v < 48; ++v)
    for (int u = 0; u < 64; ++u) {
      if ((u == 3 && v == 3) || (u == 4 && v == 4) || (u == 5 && v == 5)) {
        EXPECT_EQ(back.at(u, v), 0.0f);
        continue;
      }
      EXPECT_NEAR(back.at(u, v), d.at(u, v), 0.0005 + 1e-6);
    }
  DepthLoadOptions shift;
  shift.depth_shift_mm = -13.354;
  const DepthImage shifted = loadDepthPng(path, &cam, shift);
  EXPECT_NEAR(shifted.at(1, 0), (501 - 13.354) / 1000.0, 1e-6);
  EXPECT_EQ(shifted.at(3, 3), 0.0f);  // invalid stays invalid
}

TEST(DepthPng, BadFiles) {
  const fs::path d = tmpDir();
  EXPECT_ERROR_HAS(loadDepthPng((d / "none.png").string()), "none.png", "cannot open");
  EXPECT_ERROR_HAS(loadDepthPng(d.string()), "is a directory", "depth image expected");
  // Truncated: a valid 16-bit PNG cut in half.
  cv::Mat m(100, 120, CV_16UC1);
  cv::randu(m, 0, 4000);
  cv::imwrite((d / "full.png").string(), m);
  {
    std::ifstream in(d / "full.png", std::ios::binary);
    std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    std::ofstream(d / "trunc.png", std::ios::binary) << bytes.substr(0, bytes.size() / 2);
    std::ofstream(d / "header.png", std::ios::binary) << bytes.substr(0, 40);
  }
  EXPECT_ERROR_HAS(loadDepthPng((d / "trunc.png").string()), "trunc.png", "decode");
  EXPECT_ERROR_HAS(loadDepthPng((d / "header.png").string()), "header.png", "decode");
  std::ofstream(d / "text.png") << "this is not a png";
  EXPECT_ERROR_HAS(loadDepthPng((d / "text.png").string()), "text.png", "decode");
  cv::imwrite((d / "gray8.png").string(), cv::Mat(100, 120, CV_8UC1, cv::Scalar(7)));
  EXPECT_ERROR_HAS(loadDepthPng((d / "gray8.png").string()), "gray8.png", "8-bit");
  cv::imwrite((d / "rgb.png").string(), cv::Mat(100, 120, CV_8UC3, cv::Scalar(1, 2, 3)));
  EXPECT_ERROR_HAS(loadDepthPng((d / "rgb.png").string()), "rgb.png", "colour");
  cv::imwrite((d / "rgb16.png").string(), cv::Mat(100, 120, CV_16UC3, cv::Scalar(1, 2, 3)));
  EXPECT_ERROR_HAS(loadDepthPng((d / "rgb16.png").string()), "rgb16.png", "single-channel");
  const CameraModel cam(512, 424, 366, 366, 256, 207, {}, "cam.yaml");
  EXPECT_ERROR_HAS(loadDepthPng((d / "full.png").string(), &cam), "full.png", "120x100", "cam.yaml", "512x424");
  EXPECT_ERROR_HAS(writeDepthPng((d / "no_such_dir" / "x.png").string(), DepthImage(4, 4, 1.0f)), "x.png", "cannot write");
}

// OpenCV picks its decoder from the content. A file carrying the DICOM magic ("DICM" at byte
// 128) reached the GDCM reader, which aborts the process on malformed input; the fuzzer found
// dicm_magic.png, a damaged PNG signature with those bytes at the end. Both image loaders must
// refuse such files with an error before any decoder runs.
TEST(ImageFiles, FormatsOutsideTheAcceptedOnesAreRefusedBeforeDecoding) {
  const fs::path d = tmpDir();
  std::string dicom(128, '\0');
  dicom += "DICM";
  dicom += std::string(64, '\x7f');
  std::ofstream(d / "scan.dcm", std::ios::binary) << dicom;
  for (const std::string& path : {kData + "/dicm_magic.png", (d / "scan.dcm").string()}) {
    EXPECT_ERROR_HAS(loadDepthPng(path), path.c_str(), "not a PNG file");
    EXPECT_ERROR_HAS(loadGrayImage(path), path.c_str(), "not a PNG, JPEG, TIFF, BMP or PNM file");
  }
  // The accepted formats still load, whatever their file name says.
  cv::Mat gray(12, 16, CV_8UC1, cv::Scalar(9));
  for (const char* ext : {".png", ".jpg", ".tiff", ".bmp", ".pgm"}) {
    std::vector<unsigned char> bytes;
    ASSERT_TRUE(cv::imencode(ext, gray, bytes)) << ext;
    const fs::path p = d / (std::string("image") + ext + ".bin");
    std::ofstream(p, std::ios::binary).write(reinterpret_cast<const char*>(bytes.data()), static_cast<std::streamsize>(bytes.size()));
    const GrayImage back = loadGrayImage(p.string());
    EXPECT_EQ(back.width, 16) << ext;
    EXPECT_EQ(back.height, 12) << ext;
  }
}

TEST(Extrinsics, QuaternionAndRpyAndRoundTrip) {
  const Extrinsics e = parseExtrinsics(
      "parent_frame: j2s7s300_link_base\nchild_frame: kinect2_ir_optical_frame\n"
      "translation: [1.0, -0.5, 0.8]\nrotation: [0.0, 0.0, 0.7071068, 0.7071068]\n",
      "x.yaml");
  EXPECT_EQ(e.parent_frame, "j2s7s300_link_base");
  EXPECT_EQ(e.child_frame, "kinect2_ir_optical_frame");
  EXPECT_TRUE(e.X_parent_child.translation().isApprox(Eigen::Vector3d(1.0, -0.5, 0.8)));
  // 90° about z: the child x axis is the parent y axis.
  EXPECT_TRUE((e.X_parent_child.linear() * Eigen::Vector3d::UnitX()).isApprox(Eigen::Vector3d::UnitY(), 1e-6));
  const Extrinsics r = parseExtrinsics("translation: [0, 0, 0]\nrpy: [0.1, -0.2, 0.3]\n", "r.yaml");
  // ROS convention: R = Rz(y) Ry(p) Rx(r), checked against the explicit product.
  const Eigen::Matrix3d Rz = Eigen::AngleAxisd(0.3, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  const Eigen::Matrix3d Ry = Eigen::AngleAxisd(-0.2, Eigen::Vector3d::UnitY()).toRotationMatrix();
  const Eigen::Matrix3d Rx = Eigen::AngleAxisd(0.1, Eigen::Vector3d::UnitX()).toRotationMatrix();
  EXPECT_TRUE(r.X_parent_child.linear().isApprox(Rz * Ry * Rx, 1e-12));
  const std::string path = (tmpDir() / "rt.yaml").string();
  writeExtrinsics(path, e);
  const Extrinsics back = loadExtrinsics(path);
  EXPECT_EQ(back.parent_frame, e.parent_frame);
  EXPECT_TRUE(back.X_parent_child.isApprox(e.X_parent_child, 1e-12));
}

TEST(Extrinsics, Errors) {
  EXPECT_ERROR_HAS(loadExtrinsics("/nonexistent/x.yaml"), "x.yaml", "cannot open");
  EXPECT_ERROR_HAS(parseExtrinsics("translation: [0, 0, 0]\nrotation: [0, 0, 0, 0.9]\n", "q.yaml"), "q.yaml",
                   "rotation", "unit length", "0.9");
  EXPECT_ERROR_HAS(parseExtrinsics("translation: [0, 0, 0]\nrotation: [0, 0, 0, 1.002]\n", "q.yaml"), "unit length");
  EXPECT_NO_THROW(parseExtrinsics("translation: [0, 0, 0]\nrotation: [0, 0, 0, 1.0005]\n", "q.yaml"));
  EXPECT_ERROR_HAS(parseExtrinsics("translation: [0, 0]\nrotation: [0, 0, 0, 1]\n", "t.yaml"), "t.yaml", "translation", "3 numbers");
  EXPECT_ERROR_HAS(parseExtrinsics("rotation: [0, 0, 0, 1]\n", "t.yaml"), "translation", "missing");
  EXPECT_ERROR_HAS(parseExtrinsics("translation: [0, .nan, 0]\nrotation: [0, 0, 0, 1]\n", "t.yaml"), "translation[1]", "finite");
  EXPECT_ERROR_HAS(parseExtrinsics("translation: [0, 0, 0]\n", "t.yaml"), "rotation", "missing");
  EXPECT_ERROR_HAS(parseExtrinsics("translation: [0, 0, 0]\nrotation: [0, 0, 0, 1]\nrpy: [0, 0, 0]\n", "t.yaml"), "not both");
  EXPECT_ERROR_HAS(parseExtrinsics("translation: [0, 0, 0]\nrpy: [0, x, 0]\n", "t.yaml"), "rpy[1]", "not a number");
  EXPECT_ERROR_HAS(parseExtrinsics("[1, 2]", "t.yaml"), "t.yaml", "map");
  EXPECT_ERROR_HAS(parseExtrinsics("translation: [0, 0\n", "t.yaml"), "t.yaml", "YAML");
}
