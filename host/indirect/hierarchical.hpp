#pragma once
// The hierarchical exchange of the radiosity mode (docs/method.md, "Hierarchical exchange"):
// rooms of building scale, where the dense exchange (n^2 form factors) no longer fits.
//
// Every face's patches (AnyPatchLayout, the same as the dense exchange's) are the leaves of a
// quadtree over the face: the sources. Every receiver (a patch, a working-plane node, a
// sensor) gathers from source nodes, each at the coarsest level where the link's estimated
// error, F (size_s / d), is at most k_link_error_per_tolerance * radiosity_tolerance and the
// node is in view all or nothing; otherwise the node is split. This is the source half of
// hierarchical radiosity (Hanrahan, Salzman, Aupperle 1991) with an oracle that does not depend
// on the emission, so the links survive a luminaire move. Receivers stay at full resolution:
// each link's F is the exact mean over its receiver of the form factor to the node's rectangle
// (Gauss points, Lambert's formula), so a uniformly bright node is gathered exactly and the
// only approximation is the radiosity's variation across a node far away. Each link's F is
// computed once, on the device, with the occluders' visibility.
//
// An update solves (I - rho K) B = rho E with BiCGSTAB, warm-started, where K pulls the
// radiosities up the trees and gathers along the links. Closure: each leaf's links (those of
// the leaf and of its ancestors) carry a fraction c of the flux it emits, within a few per cent
// of 1 (a node stands for its leaves with its mean kernel). K carries one factor, gamma =
// sum A B / sum A B c of the answer, so that every lumen leaving the patches arrives somewhere
// (energy balance exact to the solve's tolerance) without moving light between patches: a
// per-patch 1 / c would double the local error (docs/method.md).
#include <luxgrid/geometry.hpp>
#include <luxgrid/scene.hpp>

#include <cstdint>
#include <vector>

#include "host/cl/cl_runtime.hpp"
#include "host/indirect/radiosity_any.hpp"
#include "host/scene/occluders.hpp"

namespace luxgrid::detail {

/// Links the hierarchical exchange may hold (8 bytes each: 960 MB at most, about 100 million
/// for a 2000 m2 floor at the defaults), refused as they are found, before their form factors
/// are computed, with what to change.
inline constexpr long long k_max_hierarchical_links = 120'000'000;
/// Patches (leaves) the hierarchical exchange may hold.
inline constexpr long long k_max_hierarchical_patches = 2'000'000;
/// The refinement oracle's scale: a link is kept when F size_s / d is at most this times
/// radiosity_tolerance (calibrated in docs/method.md against the dense exchange).
inline constexpr double k_link_error_per_tolerance = 0.04;

class HierarchicalRadiosity : public AnyExchange {
 public:
  /// As AnyRadiosity; `tolerance`: the scene's radiosity_tolerance. More links than
  /// `link_budget` throw InputError (at /radiosity_tolerance) before any is evaluated.
  HierarchicalRadiosity(ClRuntime& runtime, const Scene& scene, const std::vector<SceneFace>& faces,
                        const std::vector<std::vector<CellPart>>& parts, const Occluders& occluders,
                        const std::vector<Sensor>* points, double tolerance,
                        long long link_budget = k_max_hierarchical_links);

  /// One update from the flat direct texel values (initial lux, face order); the solve starts
  /// from the previous update's radiosities.
  void run(const std::vector<float>& direct_lux, AnyRadiosityRun& out) override;

  std::size_t patch_count() const override { return layout_.patches.size(); }
  const char* exchange_name() const override { return "hierarchical"; }
  const char* method() const override { return "radiosity-bicgstab"; }
  double tolerance() const override { return tolerance_; }
  const AnyPatchLayout& layout() const { return layout_; }
  std::size_t link_count() const { return src_.size(); }
  double setup_ms() const { return setup_ms_; }

 private:
  struct Node {
    int child[4] = {-1, -1, -1, -1};
    int parent = -1;
    int patch = -1;         // a leaf of the enclosure: its patch
    bool cylinder = false;  // a cylindrical sensor
    double area = 0.0;      // present area (0 for a point)
    double size = 0.0;      // the rectangle's diagonal (0 for a point)
    Vec3 centre{0, 0, 0};   // area-weighted centroid (a point's position)
    Vec3 corner{0, 0, 0}, u{0, 0, 0}, v{0, 0, 0}, normal{0, 0, 0};
    double fill = 1.0;      // area / rectangle area
    int tu0 = 0, tu1 = 0, tv0 = 0, tv1 = 0;  // texel range on its face
    bool leaf() const { return child[0] < 0; }
  };

  int build_face(std::size_t face, const std::vector<int>& blocks, int nbu, int nbv, int c0, int c1, int r0, int r1,
                 int parent);
  void finish_node(int index, std::size_t face);
  void refine(int r, int s, std::vector<std::int32_t>& out, long long& budget) const;
  void gather(std::size_t first, std::size_t last, const std::vector<double>& Bp, std::vector<double>& H) const;
  void pull(const std::vector<double>& B);
  void gather_rows(std::size_t first, std::size_t last, std::vector<double>& H) const;
  void apply(const std::vector<double>& B, std::vector<double>& H, bool all_receivers);
  void gather_points();
  double energy_factor(const std::vector<double>& B) const;

  long long link_budget_ = k_max_hierarchical_links;  // before layout_: the constructor's order
  double tolerance_ = 0.0;
  AnyPatchLayout layout_;
  const Occluders* occluders_ = nullptr;  // during construction only
  std::vector<Node> nodes_;               // the sources' trees, then one node per point
  std::size_t source_nodes_ = 0;          // nodes [0, source_nodes_) are the sources' trees
  std::vector<int> receiver_node_;        // per receiver (patches, then points): its node
  double epsilon_ = 0.0;
  // Links in rows by receiver (CSR; patches, then points): row i holds [start_[i], start_[i + 1]).
  std::vector<std::size_t> start_;
  std::vector<std::int32_t> src_;
  std::vector<float> coef_;
  std::vector<double> closure_;           // per patch: c
  double gamma_ = 1.0;                    // the energy factor K carries (energy_factor)
  std::vector<double> rho_;
  std::vector<double> warm_B_;
  std::vector<double> warm_H_;  // K warm_B_ for every receiver (patches, then points)
  std::vector<double> Bp_;      // the source nodes' radiosities (pull)
  double setup_ms_ = 0.0;
};

}  // namespace luxgrid::detail
