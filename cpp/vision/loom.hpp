// What a flow field says about the motion along the optical axis: loom (paper eq 9), the scale
// change against a snapshot (eq 10), and the field's mean flow
// (docs/model.md § Loom and the height filter).
#pragma once

#include <Eigen/Core>

#include "vision/i2a.hpp"

namespace snaphover {

// Loom L = Zdot/Z per frame interval from a frame-to-frame flow field (paper eq 9):
// L = -(mean u of the right half - mean u of the left half) / (2 d), with 2 d the distance
// between the x centroids of the two halves. The halves are taken as mirror pairs of grid
// points (same row, mirrored column, both valid) so that a rotation cancels even when some
// patches are invalid; with all points valid it is eq 9 as written. NaN if no pair is valid.
double loom(const FlowField& field);
// Image scale change s = (u_R - u_L) / (2 d) of a snapshot-to-current field (= -loom).
double scale_change(const FlowField& field);
// Mean of the valid vectors of a flow field (px); NaN if none is valid.
Eigen::Vector2d mean_flow(const FlowField& field);

}  // namespace snaphover
