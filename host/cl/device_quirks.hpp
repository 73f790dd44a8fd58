#pragma once
// Device quirks, as named predicates (never a vendor test buried in a launch).
#include <luxgrid/devices.hpp>

namespace luxgrid::detail {

/// CPU OpenCL drivers (PoCL here) implement read_imagef in software: four image fetches per
/// lookup cost more than four loads from a buffer (PLATFORM.md: 16-24 M vs 20-26 M lookups/s).
/// On such devices the LID atlas goes into a plain buffer with the same layout.
inline bool image_reads_are_slow(const DeviceInfo& d) { return d.type == "cpu"; }

/// PoCL does not vectorise the scalar texel kernel across work items (its luminaire loop keeps
/// the work-item loop from being innermost), so CPU devices run the explicit float8 kernel,
/// eight texels per work item. GPUs run one texel per work item.
inline bool prefers_explicit_vectors(const DeviceInfo& d) { return d.type == "cpu"; }

/// Preferred work-group size of the texel kernels: PoCL is best at its default or 256
/// (4096 is 1.5-2.5x slower, PLATFORM.md); GPUs at 128-256.
inline std::size_t preferred_texel_work_group(const DeviceInfo& d) { return d.type == "cpu" ? 256 : 128; }

}  // namespace luxgrid::detail
