// Thresholds of the platform detectors and their outlier rejection (Challenge 1). Every field is
// a parameter of aerie-agent (`platform.detector.*`, agent/agent_params.cpp) and of
// `aerie detect --ch1`; the initialisers are the defaults, chosen on rendered fisheye frames
// (agent/landing/README.md says how). Plain data, no OpenCV.
#pragma once

namespace aerie::landing {

struct DetectorConfig {
  // The platform (MBZIRC.md): square deck, a cross of bars of this width.
  double deck_size_m = 1.5;   // [m] side of the deck
  double bar_width_m = 0.15;  // [m] width of a cross bar
  double bar_length_m = 1.0;  // [m] inner diameter of the ring: the bars' visible length

  // Line segments (EDLines, cv::ximgproc::EdgeDrawing).
  int gradient_threshold = 10;     // [grey levels] gradient magnitude of an edge pixel
  int anchor_threshold = 2;        // [grey levels] anchor: gradient over its neighbours by this
  double blur_sigma_px = 1.0;      // [px] EdgeDrawing's Gaussian smoothing
  double line_fit_error_px = 1.0;  // [px] largest fitting error of a segment
  int min_line_length_px = 8;      // [px] shorter segments are dropped
  // Pyramid: the image (or region of interest) is halved while the deck would still span more
  // than this many pixels, at most max_pyramid_level times.
  double pyramid_min_deck_px = 70;  // [px]
  int max_pyramid_level = 2;
  // Region of interest from the track prior: the predicted deck position's uncertainty radius
  // plus this margin, projected into the image.
  double roi_margin_m = 0.5;  // [m]

  // Segments on the deck plane: pieces of one straight edge (the fisheye bends straight lines,
  // so EDLines cuts them) are merged when this close in direction, offset and gap.
  double merge_angle_deg = 4;    // [deg]
  double merge_offset_m = 0.03;  // [m] plus one pixel's footprint
  double merge_gap_m = 0.05;     // [m] plus two pixels' footprint

  // Quadrilateral detector: four segments whose ends meet.
  double quad_min_side_m = 0.35;          // [m] segments shorter than this are no side
  double quad_corner_gap_m = 0.35;        // [m] an end this close to the corner meets it
  double quad_min_corner_angle_deg = 50;  // [deg] sides meet at a corner at least this steep

  // Cross detector: segments -> polar lines -> clusters of two collinear segments pointing at each
  // other across a gap -> two parallel clusters (one bar's two edges, 2 x 2 segments).
  double cross_min_segment_m = 0.08;    // [m]
  double cross_line_angle_deg = 6;      // [deg] two segments on one line: direction ...
  double cross_line_offset_m = 0.04;    // [m] ... and offset (plus a pixel's footprint)
  double cross_gap_min_m = 0.04;        // [m] gap between their inner ends
  double cross_gap_max_m = 0.4;         // [m]
  double cross_parallel_angle_deg = 8;  // [deg] the two lines of a bar
  double cross_width_min_m = 0.05;      // [m] distance between them
  double cross_width_max_m = 0.4;       // [m]

  // Outlier rejection: Gaussian likelihoods L(y, mu, sigma) = exp(-(y - mu)^2 / (2 sigma^2)) of
  // the reprojected measurements, times the track prior's position likelihood; a detection
  // whose product is below min_score is dropped.
  double sigma_ratio = 0.08;    // [-] quad diagonal ratio d1/d2, nominal 1
  double sigma_scale = 0.08;    // [-] quad scale (d1 + d2) / (2 sqrt(2) deck_size), nominal 1
  double sigma_width_m = 0.03;  // [m] cross bar widths w1, w2, nominal bar_width_m
  double sigma_diag_m = 0.04;   // [m] cross gap diagonals c1, c2, nominal sqrt(2) bar_width_m
  double min_score = 0.2;       // [-]
  // Detections of the two detectors (or two bars of the cross) closer than this are one.
  double duplicate_radius_m = 0.4;  // [m]
};

}  // namespace aerie::landing
