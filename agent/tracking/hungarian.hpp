// Minimum-cost assignment (Kuhn's Hungarian method with potentials, O(n^2 m) for n <= m): the
// tracker's association of detections to tracks (paper: "Object Detection, Tracking, and
// Servoing").
#pragma once

#include <Eigen/Core>
#include <limits>
#include <vector>

namespace aerie::tracking {

// For each row of `cost` (rows x cols, any shape, finite entries or +infinity for a pair that
// must never be assigned), the column assigned to it or -1: the assignment of min(rows, cols)
// pairs of least total cost among those that avoid infinite entries as far as possible; a row
// whose only possible columns are infinite stays unassigned.
// @throws std::invalid_argument for a NaN or negative infinite entry.
std::vector<int> hungarian(const Eigen::MatrixXd& cost);

}  // namespace aerie::tracking
