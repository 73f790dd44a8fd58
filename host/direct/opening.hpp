#pragma once
// Luminaires of real size (contract, "Luminaires of real size: the luminous opening";
// docs/direct.md, "Luminous openings"). The opening is cut into flat parts: a flat rectangle or
// disk is one part that emits both ways with the luminaire's intensity; a box has six faces and
// a cylinder two caps and a ring of facets, each emitting only to its own side with its share
// of the intensity, I(d) A_k max(0, n_k . d) / sum_j A_j max(0, n_j . d), which the kernels
// compute in closed form (lg_part_share), so that the parts add up to I(d) exactly. Each part is
// integrated by a tensor Gauss-Legendre rule whose resolution depends on the distance from the
// opening: the kernels take, for every texel, the rule of the distance band its centre lies
// in, so that far from the opening an area source costs a few points and only near it many.
// No OpenCL here: the engine turns the points into device luminaires.
#include <luxgrid/photometry.hpp>
#include <luxgrid/scene.hpp>

#include <array>
#include <cstddef>
#include <vector>

#include "host/cl/device_types.hpp"

namespace luxgrid::detail {

/// One flat part of an opening, in the luminaire's frame (metres).
struct OpeningPart {
  Vec3 centre{0, 0, 0};
  Vec3 axis_a{0, 0, 0};  ///< half-extent vector (rectangle) or a radius vector (disk)
  Vec3 axis_b{0, 0, 0};  ///< the other half-extent or radius vector, orthogonal to axis_a
  bool round = false;
  Vec3 normal{0, 0, 0};  ///< outward unit normal; zero: a flat opening that emits both ways
  double area = 0.0;
};

struct OpeningModel {
  OpeningShape shape;
  Vec3 half_extent{0, 0, 0};  ///< half sizes of its bounding box in the luminaire's frame
  std::vector<OpeningPart> parts;
  int share = LG_SHARE_ALL;  ///< LG_SHARE_* (kernels/luxgrid_types.h)
  std::array<double, 4> side_heights{0, 0, 0, 0};  ///< a box's luminous sides (+x, +y, -x, -y)
  bool is_point() const { return parts.empty(); }
};

/// The parts of a shape (luminous_opening_shape). A point gives no parts.
OpeningModel opening_model(const OpeningShape& shape);

/// Part k's share of the intensity toward the unit direction d (luminaire frame); the shares of
/// the parts add up to 1 (kernels/photometric.h, lg_part_share, computes the same).
double part_share(const OpeningModel& model, std::size_t part, const Vec3& d);

/// One quadrature point of an opening: its place in the luminaire's frame, its weight (the
/// weights of one part add up to 1) and its part.
struct EmitterPoint {
  Vec3 offset{0, 0, 0};
  double weight = 0.0;
  std::size_t part = 0;
};

/// The points used where the distance e from the opening's bounding box lies in [e_lo, e_hi).
struct EmitterLevel {
  double e_lo = 0.0;
  double e_hi = 0.0;
  std::vector<EmitterPoint> points;
};

/// The distance bands and their rules, from the farthest (one point per part) to the nearest
/// (from e = 0). Pose-independent, so the device luminaire count is fixed at setup.
std::vector<EmitterLevel> emitter_levels(const OpeningModel& model);

}  // namespace luxgrid::detail
