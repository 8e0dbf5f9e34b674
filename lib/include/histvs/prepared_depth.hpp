#pragma once
// Depth maps prepared for the interaction matrices (docs/derivation.md
// section 12): holes filled, pixels that see nothing given their rule,
// occlusion edges given to the surface that owns them, so that every value is
// finite and positive. A sensor's or renderer's map (a DepthView) is raw; a
// PreparedDepthView is a map prepareDepthMap made, and the features' passes
// read only those. Their overloads that take a raw map prepare it first as
// the exact depth mode does (depth_mode.hpp), so no path reads a raw map as
// it is (docs/usage.md).
#include <vector>

#include "histvs/image_view.hpp"
#include "histvs/stage_options.hpp"

namespace histvs {

// The options for a feature whose intensity gradient reaches `reach` pixels
// (kernels::gradientRadius): the pixels whose gradient spans an occlusion
// edge must carry the near depth (docs/derivation.md [photometric-edge]), so
// both radii are at least `reach`, unless the rule is off (0).
DepthEdgeOptions widenedToReach(DepthEdgeOptions options, int reach);

// Every depth must be positive metres, 0 (not measured) or +inf (nothing
// there); throws InvalidArgument naming the first pixel that is NaN or
// negative, and its value.
void checkDepthMap(const DepthView& depth);

// A prepared map, read where it is (never copied): only prepareDepthMap
// makes one, and copyTo copies one. Empty: no map (the frame's constant Z).
class PreparedDepthView {
 public:
  PreparedDepthView() = default;
  const DepthView& view() const { return view_; }
  bool empty() const { return view_.empty(); }
  int width() const { return view_.width; }
  int height() const { return view_.height; }
  // The map copied densely into `buffer`, and the prepared view of the copy.
  PreparedDepthView copyTo(std::vector<float>& buffer) const;

 private:
  explicit PreparedDepthView(const DepthView& v) : view_(v) {}
  friend PreparedDepthView prepareDepthMap(const DepthView&, const DepthEdgeOptions&, int, std::vector<float>&,
                                           std::vector<float>&);
  DepthView view_;
};

// `depth` checked and prepared into `out` (width * height floats, dense)
// with the edge radius `edge_radius`: every value finite and positive; the
// view of `out`, valid while `out` is. `scratch` is resized as needed.
PreparedDepthView prepareDepthMap(const DepthView& depth, const DepthEdgeOptions& options, int edge_radius,
                                  std::vector<float>& out, std::vector<float>& scratch);

}  // namespace histvs
