#include "setik/perception/self_filter.hpp"

#include <algorithm>
#include <cmath>
#include <cstring>

#include "filter_kernel.hpp"
#include "baseline_ops.hpp"
#include "setik/error.hpp"
#include "setik/simd.hpp"

namespace setik {

void SelfFilterOptions::validate(const std::string& source, const std::string& field_prefix) const {
  if (!std::isfinite(scale) || scale <= 0) throw Error(source, field_prefix + "scale", "must be positive and finite");
  if (!std::isfinite(padding_m) || padding_m < 0)
    throw Error(source, field_prefix + "padding_m", "must be >= 0 and finite");
  if (!std::isfinite(tolerance_m) || tolerance_m < 0)
    throw Error(source, field_prefix + "tolerance_m", "must be >= 0 and finite");
}

namespace {
using FilterFn = int (*)(const float*, const float*, float*, std::uint8_t*, float, int, int);

// The widest per-pixel test of `level` this build has (filter_kernel.hpp).
FilterFn filterKernel([[maybe_unused]] SimdLevel level) {
#if defined(SETIK_X86_DISPATCH)
  if (level == SimdLevel::Avx512) return perception_detail::filterRunAvx512;
  if (level == SimdLevel::Avx) return perception_detail::filterRunAvx;
#endif
  return perception_detail::filterRun<perception_detail::BaselineOps>;
}

RenderOptions filterRenderOptions() {
  RenderOptions o;
  o.labels = false;
  return o;
}
}  // namespace

SelfFilter::SelfFilter(RobotModelPtr model, const CameraModel& camera, const Eigen::Isometry3d& X_BC,
                       SelfFilterOptions options)
    : model_(std::move(model)), kin_(model_), options_(options), X_CB_(X_BC.inverse()),
      renderer_(camera, filterRenderOptions()) {
  options_.validate();
  if (!model_->hasGeometry())
    throw Error(model_->source().empty() ? model_->name() : model_->source() + " (" + model_->name() + ")",
                "self-filter", "the chain " + model_->baseLink() + " -> " + model_->tipLink() +
                    " has no collision and no visual geometry, so the robot cannot be removed from depth "
                    "images (give the URDF's links <collision> shapes, or load its meshes)");
  bool any_collision = false;
  for (const auto& l : model_->links()) any_collision = any_collision || !l.collision.empty();
  for (int i = 0; i < model_->numLinks(); ++i)
    for (const Shape& s : any_collision ? model_->link(i).collision : model_->link(i).visual)
      shapes_.push_back({i, s.inflated(options_.scale, options_.padding_m)});
}

void SelfFilter::renderRobot(const Kinematics& kin) {
  renderer_.begin();
  for (const LinkShape& ls : shapes_)
    renderer_.draw(ls.shape, X_CB_ * kin.X_B_link(ls.link) * ls.shape.X_parent_shape, ls.link);
  renderer_.finish();
}

void SelfFilter::filter(const Eigen::Ref<const Eigen::VectorXd>& q, const DepthImage& in, DepthImage& out,
                        MaskImage* mask) {
  if (q.size() != model_->dof())
    throw Error("SelfFilter", "q", "has " + std::to_string(q.size()) + " values, the robot has " +
                                       std::to_string(model_->dof()) + " joints");
  kin_.update(q);
  filter(kin_, in, out, mask);
}

namespace {
void checkSize(const CameraModel& cam, int width, int height, bool consistent) {
  if (width != cam.width() || height != cam.height() || !consistent)
    throw Error("SelfFilter", "depth image",
                "is " + std::to_string(width) + "x" + std::to_string(height) + ", the camera is " +
                    std::to_string(cam.width()) + "x" + std::to_string(cam.height()));
}
}  // namespace

void SelfFilter::filter(const Kinematics& kin, const DepthImage& in, DepthImage& out, MaskImage* mask) {
  checkSize(renderer_.camera(), in.width, in.height, in.size() == static_cast<std::size_t>(in.width) * in.height);
  filter(kin, DepthView(in), out, mask);  // in place when &out == &in: the copy below is skipped
}

void SelfFilter::filter(const Kinematics& kin, DepthView in, DepthImage& out, MaskImage* mask) {
  checkSize(renderer_.camera(), in.width, in.height, in.data != nullptr);
  renderRobot(kin);
  const bool copy = out.data.data() != in.data;  // in place when &out == &in: no copy
  if (copy && (out.width != in.width || out.height != in.height || out.size() != in.size()))
    out.resize(in.width, in.height);
  if (mask && (mask->width != in.width || mask->height != in.height || mask->size() != in.size()))
    mask->resize(in.width, in.height, 0);
  removed_ = 0;
  // One pass over the frame: rows (and the parts of rows) outside the robot's rectangle are
  // copied, the rectangle is copied and filtered at once.
  const DepthRenderer::Rect& r = renderer_.touched();
  const int w = in.width;
  const float t = static_cast<float>(options_.tolerance_m);
  const DepthImage& virt = renderer_.depth();
  const FilterFn filter_run = filterKernel(simdLevel());
  for (int v = 0; v < in.height; ++v) {
    const float* dm_in = in.data + static_cast<std::size_t>(v) * w;
    float* dm = out.row(v);
    std::uint8_t* mrow = mask ? mask->row(v) : nullptr;
    if (r.empty() || v < r.v0 || v > r.v1) {
      if (copy) std::memcpy(dm, dm_in, w * sizeof(float));
      if (mrow) std::memset(mrow, 0, w);
      continue;
    }
    if (copy) {
      std::memcpy(dm, dm_in, r.u0 * sizeof(float));
      std::memcpy(dm + r.u1 + 1, dm_in + r.u1 + 1, (w - r.u1 - 1) * sizeof(float));
    }
    if (mrow) {
      std::memset(mrow, 0, r.u0);
      std::memset(mrow + r.u1 + 1, 0, w - r.u1 - 1);
    }
    removed_ += filter_run(dm_in, virt.row(v), dm, mrow, t, r.u0, r.u1);
  }
}

}  // namespace setik
