#pragma once
// EN 12464-1 design checks of a scene (contract, "Calculation areas, cylindrical illuminance
// and glare"; docs/glare.md): the probes they need, and the figures, UGR and compliance table
// made from the probes' values. The engine evaluates the probes with the scene's sensors, on
// the device, with the same lookup and visibility as the texels.
#include <luxgrid/areas.hpp>
#include <luxgrid/results.hpp>
#include <luxgrid/scene.hpp>

#include <cstddef>
#include <vector>

#include "host/direct/opening.hpp"
#include "host/scene/occluders.hpp"

namespace luxgrid::detail {

/// The azimuths an observer is evaluated at: its own, or every 15 degrees for "all".
std::vector<double> observer_azimuths(const Observer& observer);

class DesignChecks {
 public:
  /// `scene` must be validated.
  explicit DesignChecks(const Scene& scene);

  /// The points to evaluate, after the scene's sensors: for each area its E points, its Ez
  /// (cylindrical) and Eh points at ez_height and its surrounding's points; for each observer
  /// and azimuth a vertical plane at the eye facing the line of sight (its indirect part is
  /// the UGR background).
  const std::vector<Sensor>& probes() const { return probes_; }

  /// Fills res.areas, res.observers and res.compliance from the probes' maintained direct and
  /// indirect values (probes() order) and from res.faces (walls and ceiling). `scene` carries
  /// the current luminaire poses.
  void evaluate(const Scene& scene, const std::vector<double>& direct_lux, const std::vector<double>& indirect_lux,
                Results& res) const;

 private:
  struct AreaProbes {
    AreaGrid grid, surrounding;
    std::size_t first_e = 0;     // grid.points.size() E probes from here
    std::vector<long> ez, eh;    // per point: the probe index, or -1 inside an obstacle
    std::size_t first_s = 0;     // surrounding.points.size() probes from here
  };
  struct ObserverProbes {
    std::vector<double> azimuths;
    std::size_t first = 0;       // one vertical probe per azimuth
  };
  ObserverResult glare(const Scene& scene, std::size_t o, const std::vector<double>& indirect_lux) const;

  std::vector<Sensor> probes_;
  std::vector<AreaProbes> areas_;
  std::vector<ObserverProbes> observers_;
  std::vector<OpeningModel> openings_;  // per luminaire: the file's luminous opening
  std::vector<Vec3> opening_centre_;    // its centroid, luminaire frame
  Occluders occluders_;
  bool occluded_ = false;
};

}  // namespace luxgrid::detail
