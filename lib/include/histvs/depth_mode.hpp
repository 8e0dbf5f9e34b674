#pragma once
// Which depth the interaction matrices are built with (docs/derivation.md [point-motion]: every
// row of L_x carries 1/Z). The paper assumes one constant Z; a simulator or
// an RGB-D sensor knows the depth of every pixel at the current pose; the
// depth map seen at the desired pose is what a teach-and-repeat set-up can
// record once. The map modes prepare each map before use: holes filled, the
// empty background put far away, occlusion edges given to the surface that
// owns them (docs/derivation.md section 12).
#include <vector>

#include "histvs/names.hpp"
#include "histvs/servo_feature.hpp"

namespace histvs {

enum class DepthMode : int {
  constant,  // the frame's constant_z everywhere (the paper)
  exact,     // the current frame's depth map
  desired,   // the desired frame's depth map, kept from setDesired
};

// How a depth map is prepared for the interaction matrices
// (kernels/depth_edges.hpp, docs/derivation.md section 12).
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

// `depth` checked and prepared into `out` (width * height floats, dense)
// with the edge radius `edge_radius`: every value finite and positive.
// `scratch` is resized as needed.
void prepareDepthMap(const DepthView& depth, const DepthEdgeOptions& options, int edge_radius,
                     std::vector<float>& out, std::vector<float>& scratch);

// The depth a feature works with, frame after frame, in a given mode.
class DepthSelector {
 public:
  explicit DepthSelector(DepthMode mode = DepthMode::constant, const DepthEdgeOptions& edges = {});
  DepthMode mode() const { return mode_; }
  const DepthEdgeOptions& edges() const { return edges_; }
  // Keeps the desired frame's depth map, prepared, when the mode needs it.
  // Throws InvalidArgument when the mode needs a depth map and the frame has
  // none, or when the map holds a NaN or negative depth.
  void setDesired(const Frame& desired);
  // The prepared depth map to use with the image of `current`, or an empty
  // view for constant Z; valid until the next call. Throws InvalidArgument
  // when the exact mode meets a frame without a depth map, or a bad depth.
  DepthView select(const Frame& current);
  // The desired frame's map prepared for use with the desired image (empty
  // when the mode is constant).
  DepthView desired() const { return desired_view_; }

 private:
  DepthMode mode_;
  DepthEdgeOptions edges_;
  std::vector<float> desired_, desired_at_current_, current_, scratch_;
  DepthView desired_view_, desired_at_current_view_;
};

}  // namespace histvs
