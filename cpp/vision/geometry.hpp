// Image geometry of the downward camera (columns = body +y, rows = body -x, optical axis =
// body +z): image displacements to body and NED metres, the derotation of an attitude change,
// the height from a scale change. The one implementation; the Python helpers call these.
#pragma once

#include <Eigen/Core>

namespace snaphover {

// Height from the scale change: exactly h / h_snap = 1 / (1 + s) for a level pinhole camera
// (an image magnified by 1 + s was taken from h_snap / (1 + s)); first order 1 - s.
double height_ratio(double scale_change);

// Derotation: the content shift (px, +columns, +rows) at the image centre that the attitude
// change from euler_ref (the reference image's roll, pitch, yaw) to euler causes, for the
// downward camera (columns = body +y, rows = body -x), small tilts: a tilt moves the centre's
// content by f (roll, pitch) in that frame's image; the reference's tilt offset is fixed on
// the ground, so in the current image it appears turned by the heading change, -dpsi (the
// same matrix in body (x, y) and image (+columns, +rows)). Subtract it from a measured
// displacement to leave the translation. Without the turn a 4 deg trim roll and a 7 deg
// heading change leave ~2 px (~0.5 cm at 1 m).
Eigen::Vector2d attitude_shift_px(const Eigen::Vector3d& euler, const Eigen::Vector3d& euler_ref,
                                  double focal_px);

// A content displacement px = (+columns, +rows) seen from height h (m) with focal length f
// (px) is the body displacement (dx_b, dy_b) = (px_rows h / f, -px_cols h / f) (m); the
// content moves opposite to the camera across it.
Eigen::Vector2d image_to_body(const Eigen::Vector2d& px, double focal_px, double height);
// The same displacement in NED (north, east) for a heading yaw (rad).
Eigen::Vector2d image_to_ned(const Eigen::Vector2d& px, double focal_px, double height, double yaw);

// Row by row over n displacements (n x 2: +columns, +rows) -> n x 2 (body x, y or north, east).
using DisplacementArray = Eigen::Matrix<double, Eigen::Dynamic, 2, Eigen::RowMajor>;
DisplacementArray image_to_body(const DisplacementArray& px, double focal_px, double height);
DisplacementArray image_to_ned(const DisplacementArray& px, double focal_px, double height, double yaw);

}  // namespace snaphover
