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

namespace histvs {

// How a depth map is prepared (kernels/depth_edges.hpp, docs/derivation.md
// section 12).
struct DepthEdgeOptions {
  // Pixels within this many pixels of an occlusion edge take the nearest
  // depth there (docs/derivation.md [edge-owner-rule]); 0 turns the rule off.
  // For a map used with its own image: each frame's map, the desired map at
  // the desired image.
  int edge_radius = 1;
  // The same for the desired map used with the current images (the desired
  // mode's select): wider, so that the jump stays on far-surface pixels while
  // the silhouettes are a few pixels from where the desired view saw them
  // (docs/derivation.md [desired-edge-radius]).
  int desired_edge_radius = 6;
  // Neighbouring depths farther apart than this factor are an occlusion edge.
  double edge_ratio = 1.05;
  // A hole (depth 0) takes the largest depth measured within this many
  // pixels, or else counts as empty (docs/derivation.md [depth-holes]).
  int hole_radius = 8;
  void validate() const;
};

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
